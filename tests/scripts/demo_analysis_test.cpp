// The demo report's statistics (scripts/vfreg_demo/analysis.py) on trials made here: the paired
// t-tests against answers worked by hand, the degenerate case where every pair differs by the
// same amount (which once wrote `-Infinity` into report.json), and strict JSON that any reader
// parses.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "support/command.hpp"
#include "support/files.hpp"

namespace vfreg::testing {
namespace {

namespace fs = std::filesystem;

// Runs `body` (Python, with analysis imported) and returns its exit status and output.
int run_python(const fs::path& dir, const std::string& body, std::string* out) {
  const fs::path script = dir / "script.py";
  std::ofstream(script) << "import sys\nfrom vfreg_demo import analysis, page\n" << body;
  int code = 0;
  *out = run_command(std::string("env PYTHONPATH=") + VFREG_SOURCE_DIR + "/scripts " +
                         VFREG_PYTHON + " " + script.string(),
                     &code);
  return code;
}

// Two trials per user, with and without the VF; user 3's two time differences are the same to
// rounding (-0.174 s each, as a CI run's were), the rest spread.
const char* kTrials = R"(
times = {"user 1": [(20.0, 18.5), (19.0, 18.1)], "user 2": [(15.0, 14.0), (16.0, 14.5)],
         "user 3": [(13.014, 12.84), (12.454, 12.28)]}
rms = {"user 1": [(1.0, 0.6), (1.2, 0.9)], "user 2": [(1.5, 1.0), (1.4, 1.1)],
       "user 3": [(1.1688, 0.9935), (1.6563, 1.2024)]}
trials = []
for user, pairs in times.items():
    for k, ((off_t, on_t), (off_e, on_e)) in enumerate(zip(pairs, rms[user])):
        for vf, t, e in (("off", off_t, off_e), ("on", on_t, on_e)):
            trials.append({"user": user, "trial": k + 1, "vf": vf, "completion_time_s": t,
                           "tracking_rms_mm": e, "overruns": 0, "baseline_overruns": 0,
                           "cycles": 1000})
)";

TEST(DemoAnalysis, PairsThatAllDifferByTheSameAmountHaveNoTAndTheReportStaysValidJson) {
  const fs::path dir = temp_dir("demo_analysis", "same_difference");
  std::string out;
  ASSERT_EQ(run_python(dir, std::string(kTrials) +
                                "study = analysis.user_study(trials)\n"
                                "analysis.write_json(sys.argv[0] + '.json', study)\n"
                                "print(page.p_value(study['users'][2]['ttest_time']))\n",
                       &out),
            0)
      << out;
  EXPECT_NE(out.find("undefined (each of 2 pairs differs by -0.174)"), std::string::npos) << out;

  // nlohmann's parser is strict: it refuses the NaN and Infinity that Python writes by default.
  const nlohmann::json study = read_json(dir / "script.py.json");
  const auto& degenerate = study["users"][2]["ttest_time"];
  EXPECT_TRUE(degenerate["t"].is_null());
  EXPECT_TRUE(degenerate["p"].is_null());
  EXPECT_EQ(degenerate["pairs"].get<int>(), 2);
  EXPECT_NEAR(degenerate["same_difference"].get<double>(), -0.174, 1e-12);

  // A spread pair is tested: differences (-1.5, -0.9), mean -1.2, sd 0.3·√2, so
  // t = -1.2 / (0.3·√2 / √2) = -4 and p = 2·(1 - F₁(4)) = 1 - (2/π)·atan(4) with one degree of
  // freedom.
  const auto& user1 = study["users"][0]["ttest_time"];
  EXPECT_NEAR(user1["t"].get<double>(), -4.0, 1e-9);
  EXPECT_NEAR(user1["p"].get<double>(), 1.0 - 2.0 / M_PI * std::atan(4.0), 1e-9);
  EXPECT_FALSE(user1.contains("same_difference"));
  // Over all six pairs the time differences spread, so the pooled test has a finite t.
  EXPECT_TRUE(std::isfinite(study["ttest_time_all"]["t"].get<double>()));
  fs::remove_all(dir);
}

TEST(DemoAnalysis, ANonFiniteNumberIsRefusedWhenWrittenNotLeftForTheReader) {
  const fs::path dir = temp_dir("demo_analysis", "nan");
  std::string out;
  EXPECT_NE(run_python(dir, "analysis.write_json(sys.argv[0] + '.json', {'x': float('nan')})\n",
                       &out),
            0);
  EXPECT_NE(out.find("Out of range float values are not JSON compliant"), std::string::npos)
      << out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vfreg::testing
