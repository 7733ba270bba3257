// The end-to-end demo (scripts/vfreg_demo) on its short settings: the same code path as
// scripts/demo (server, phantom, models, both robots' full runs by raster and adaptively,
// baselines, Fig. 16's sequence, the user trials, the report), checked against the run's own
// outputs; and a failing step (a robot that fails at once, an adaptive run that fails) is named,
// exits non-zero and leaves no process behind.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>

#include "support/command.hpp"
#include "support/files.hpp"

namespace vfreg::testing {
namespace {

namespace fs = std::filesystem;
using vfreg::testing::read_json;
using vfreg::testing::temp_dir;

std::string demo_command(const fs::path& dir, const std::string& env = "") {
  std::ostringstream c;
  c << "env PYTHONPATH=" << VFREG_SOURCE_DIR << "/scripts VFREG_DEMO_VFREG=" << VFREG_CLI
    << " VFREG_DEMO_VFREG_SERVER=" << VFREG_SERVER << " VFREG_DEMO_VFREG_ROBOT=" << VFREG_ROBOT
    << " " << env << " " << VFREG_PYTHON << " -m vfreg_demo --short --quiet --build-dir "
    << dir / "build" << " --report-dir " << dir / "report" << " --work-dir " << dir / "work";
  return c.str();
}

// Processes whose command line names `needle` (the run's own folder).
std::set<int> processes_naming(const std::string& needle) {
  std::set<int> pids;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "cmdline", std::ios::binary);
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (cmd.find(needle) != std::string::npos) pids.insert(std::stoi(name));
  }
  pids.erase(::getpid());
  return pids;
}

bool is_png(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in && std::string(sig + 1, 3) == "PNG" && fs::file_size(p) > 10000;
}

double eval_eps_o(const fs::path& curve, const fs::path& truth) {
  int code = 0;
  const std::string out = run_command(std::string(VFREG_CLI) + " eval curve --json --curve " +
                                          curve.string() + " --truth " + truth.string(),
                                      &code);
  EXPECT_EQ(code, 0) << out;
  return nlohmann::json::parse(out)["eps_o_mm"].get<double>();
}

TEST(Demo, ShortRunWritesAReportThatAgreesWithItsOwnOutputs) {
  const fs::path dir = temp_dir("demo", "short");
  int code = 0;
  const std::string out = run_command(demo_command(dir), &code);
  ASSERT_EQ(code, 0) << out;
  EXPECT_TRUE(processes_naming(dir.string()).empty()) << "a process outlived the demo";
  const fs::path report_dir = dir / "report", work = dir / "work";
  const nlohmann::json r = read_json(report_dir / "report.json");

  // Table 1: each ε_o is what `vfreg eval` says of the curve the run wrote; the paper's three data
  // sets, then the stage's and the PSM's adaptive explorations.
  const fs::path truth = work / "phantom" / "curve_truth.csv";
  ASSERT_EQ(r["table1"]["rows"].size(), 5u);
  EXPECT_EQ(r["table1"]["rows"][3]["data"], "Cartesian stage, adaptive");
  EXPECT_EQ(r["table1"]["rows"][4]["data"], "PSM, adaptive");
  for (const auto& row : r["table1"]["rows"]) {
    const std::string key = row["key"];
    // Every exploration's row has its exploration seconds, as its robot report says; the laser
    // scan is no exploration.
    if (key == "laser") {
      EXPECT_TRUE(row["explore_seconds"].is_null());
    } else {
      const nlohmann::json rep = read_json(work / (key + "_report.json"));
      EXPECT_EQ(row["explore_seconds"], rep["explore"]["seconds"]) << key;
      EXPECT_GT(row["explore_seconds"].get<double>(), 10.0) << key;
      EXPECT_EQ(row["explore_method"], rep["explore"]["method"]) << key;
      EXPECT_EQ(row["update_seconds"], rep["full"]["update_seconds"]) << key;
    }
    EXPECT_NEAR(row["eps_o_mm"].get<double>(), eval_eps_o(work / (key + "_curve.csv"), truth), 1e-9)
        << key;
    EXPECT_NEAR(row["rigid_only_eps_o_mm"].get<double>(),
                eval_eps_o(work / ("rigid_" + key + "_curve.csv"), truth), 1e-9)
        << key;
    // The update beats rigid alone, and both beat leaving the curve where it was.
    EXPECT_LT(row["eps_o_mm"].get<double>(), row["rigid_only_eps_o_mm"].get<double>()) << key;
    EXPECT_LT(row["rigid_only_eps_o_mm"].get<double>(), row["no_update_eps_o_mm"].get<double>());
    EXPECT_GT(row["points"].get<int>(), 100) << key;
  }
  EXPECT_NEAR(r["table1"]["rows"][0]["no_update_eps_o_mm"].get<double>(),
              eval_eps_o(work / "C_a.csv", truth), 1e-9);
  EXPECT_GT(r["table1"]["eps_gt_mm"].get<double>(), 0.0);

  // The robots' runs: the update came back and was swapped in while the loops ran.
  for (const char* slave : {"stage", "psm"}) {
    const nlohmann::json rep = read_json(work / (std::string(slave) + "_report.json"));
    const auto& sw = r["swap"][slave];
    EXPECT_EQ(sw["update_seconds"], rep["full"]["update_seconds"]) << slave;
    EXPECT_GE(sw["fixture_swaps"].get<int>(), 1) << slave;
    EXPECT_EQ(sw["watchdog_trips"].get<int>(), 0) << slave;
    EXPECT_EQ(r["exploration"][slave]["contacts"], rep["explore"]["contacts"]) << slave;
    EXPECT_EQ(r["first_trace_after_swap"][slave]["fixture_version"],
              rep["full"]["uploaded_version"]);
    // On the wall clock, under the load of the server and the other robot: the loops ran through
    // the swap (the a-priori model right before it, TeleOp's cycles on both sides of it; a VM
    // stall may drop a few: 2 s hold 1,000 cycles at 500 Hz).
    EXPECT_EQ(sw["version_before"], 0) << slave;
    EXPECT_GT(sw["teleop_cycles_in_window"].get<int>(), 600) << slave;
  }

  // The adaptive runs: each ended on its stop rule, with the predicted error it stopped at; on its
  // target, honestly (the true ε_o of the final version within 1.5 x the target, issue 29's bar).
  // The provisional versions came in over the exploration, each made with more contacts, and the
  // version the robot swapped in is the final one, made after them.
  const std::set<std::string> stops = {"target", "budget", "region_exhausted"};
  for (const char* slave : {"stage", "psm"}) {
    const std::string key = std::string(slave) + "_adaptive";
    const nlohmann::json rep = read_json(work / (key + "_report.json"));
    const auto& e = rep["explore"];
    const auto& row = r["table1"]["rows"][std::string(slave) == "stage" ? 3 : 4];
    ASSERT_EQ(row["key"], key);
    EXPECT_EQ(e["method"], "adaptive") << key;
    EXPECT_EQ(row["stop_reason"], e["stop_reason"]) << key;
    EXPECT_TRUE(stops.count(row["stop_reason"].get<std::string>()))
        << key << ": " << row["stop_reason"];
    EXPECT_EQ(row["predicted_error_mm"], e["predicted_error_mm"]) << key;
    const double target = e["target_error_mm"];
    if (row["stop_reason"] == "target") {
      EXPECT_LE(row["predicted_error_mm"].get<double>(), target) << key;
      EXPECT_LE(row["eps_o_mm"].get<double>(), 1.5 * target) << key;
    }
    const auto& rows = e["provisional"];
    ASSERT_GE(rows.size(), 1u) << key;
    double t = 0.0;
    int contacts = 0, version = 0;
    for (const auto& v : rows) {
      EXPECT_GT(v["seconds"].get<double>(), t) << key;
      EXPECT_GE(v["contacts"].get<int>(), contacts) << key;
      EXPECT_GT(v["version"].get<int>(), version) << key;
      EXPECT_GT(v["true_error_mm"].get<double>(), 0.0) << key;
      t = v["seconds"], contacts = v["contacts"], version = v["version"];
    }
    EXPECT_LE(t, e["seconds"].get<double>()) << key;
    EXPECT_LE(contacts, e["contacts"].get<int>()) << key;
    EXPECT_GT(rep["full"]["uploaded_version"].get<int>(), version) << key;
    EXPECT_EQ(rep["trace"]["fixture_version"], rep["full"]["uploaded_version"]) << key;
    // The figure's numbers: the run's own rows, its final ε_o and the raster run's beside it.
    const auto& p = r["adaptive"][slave];
    EXPECT_EQ(p["provisional"], rows) << key;
    EXPECT_EQ(p["final"]["eps_o_mm"], row["eps_o_mm"]) << key;
    EXPECT_EQ(p["raster"]["eps_o_mm"],
              r["table1"]["rows"][std::string(slave) == "stage" ? 0 : 1]["eps_o_mm"]);
    EXPECT_EQ(p["raster"]["seconds"],
              read_json(work / (std::string(slave) + "_report.json"))["explore"]["seconds"]);
    EXPECT_EQ(p["clock"], "sim") << key;
    if (!p["allocations_in_cycles"].is_null()) {  // (null in sanitizer builds)
      EXPECT_EQ(p["allocations_in_cycles"], 0) << key;
    }
    EXPECT_EQ(read_json(report_dir / "data" / "explore_progress.json")[slave], p) << key;
    // Its contacts under report/data, each with the first version made with it.
    const std::string contacts_csv =
        vfreg::testing::read_text(report_dir / "data" / ("contacts_" + key + ".csv"));
    EXPECT_EQ(contacts_csv.rfind("x,y,z,nx,ny,nz,version\r\n", 0), 0u) << key;  // (csv's CRLF)
    EXPECT_EQ(std::count(contacts_csv.begin(), contacts_csv.end(), '\n'),
              e["contacts"].get<int>() + 1)
        << key;
  }
  // The terminal summary shows the adaptive rows with their seconds and stop.
  EXPECT_NE(out.find("PSM, adaptive"), std::string::npos) << out;
  EXPECT_NE(out.find("(stop: "), std::string::npos) << out;

  // The user study: 3 users x 2 trials x VF off / on, each as its robot report says, with
  // t-tests computed from them.
  const auto& trials = r["trials"];
  ASSERT_EQ(trials.size(), 12u);
  for (const auto& t : trials) {
    const std::string tag = "trial_u" + std::string(1, t["user"].get<std::string>().back()) + "_t" +
                            std::to_string(t["trial"].get<int>()) + "_vf" +
                            t["vf"].get<std::string>();
    const nlohmann::json rep = read_json(work / (tag + "_report.json"));
    EXPECT_EQ(t["tracking_rms_mm"], rep["trace"]["tracking_rms_mm"]) << tag;
    EXPECT_EQ(t["completion_time_s"], rep["trace"]["completion_time_s"]) << tag;
    EXPECT_EQ(rep["trace"]["vf"].get<bool>(), t["vf"] == "on") << tag;
    EXPECT_EQ(t["clock"], "sim") << tag;  // reproducible trials, whatever the machine's load
    EXPECT_EQ(read_json(work / (tag + "_stats.json"))["clock"], "sim") << tag;
  }
  EXPECT_EQ(r["user_study"]["clock"], "sim");
  EXPECT_GT(r["user_study"]["loop_time_s"].get<double>(), r["user_study"]["wall_s"].get<double>());
  for (const auto& u : r["user_study"]["users"]) {
    const double p = u["ttest_rms"]["p"];
    EXPECT_GE(p, 0.0);
    EXPECT_LE(p, 1.0);
    EXPECT_EQ(u["rms_on_mm"].size(), 2u);
  }

  // Fig. 16's sequence: the error falls from the first iteration to the last.
  const auto& seq = r["registration_sequence"];
  ASSERT_EQ(seq.size(), 8u);
  EXPECT_GT(seq[0]["eps_o_mm"].get<double>(), seq[6]["eps_o_mm"].get<double>());
  EXPECT_EQ(seq[0]["iterations"].get<int>(), 1);

  // The page shows every figure; each is a PNG with its data beside it.
  const std::string html = vfreg::testing::read_text(report_dir / "index.html");
  EXPECT_NE(html.find("PSM, adaptive"), std::string::npos);
  EXPECT_NE(html.find("exploration [s]"), std::string::npos);
  ASSERT_EQ(r["figures"].size(), 8u);
  std::set<std::string> files;
  for (const auto& f : r["figures"]) {
    const std::string file = f["file"];
    EXPECT_TRUE(is_png(report_dir / file)) << file;
    EXPECT_NE(html.find(file), std::string::npos) << file;
    files.insert(file);
  }
  EXPECT_TRUE(files.count("fig12_adaptive_touches.png"));
  EXPECT_TRUE(files.count("explore_progress.png"));
  for (const char* data :
       {"curve_error.csv", "trials.csv", "contacts_psm.csv", "scan_plan_stage.csv",
        "contact_force_stage.csv", "lateness_psm.json", "registration/sequence.json",
        "contacts_stage_adaptive.csv", "contacts_psm_adaptive.csv", "explore_progress.json"})
    EXPECT_TRUE(fs::exists(report_dir / "data" / data)) << data;
  fs::remove_all(dir);
}

TEST(Demo, AFailingStepIsNamedAndLeavesNoProcessBehind) {
  const fs::path dir = temp_dir("demo", "failing");
  int code = 0;
  // The robot "crashes" at once: the explorations step fails after the server has started.
  const std::string out =
      run_command(demo_command(dir, "VFREG_DEMO_VFREG_ROBOT=/bin/false"), &code);
  EXPECT_NE(code, 0) << out;
  EXPECT_NE(out.find("step 'explorations"), std::string::npos) << out;
  EXPECT_NE(out.find("robot-stage exited 1"), std::string::npos) << out;
  EXPECT_TRUE(processes_naming(dir.string()).empty()) << "the server outlived the failed demo";
  EXPECT_FALSE(fs::exists(dir / "report" / "report.json"));
  fs::remove_all(dir);
}

TEST(Demo, AFailedAdaptiveRunFailsItsStepAtOnceAndLeavesNoProcessBehind) {
  const fs::path dir = temp_dir("demo", "adaptive_fails");
  // The adaptive runs "crash" as they start; the raster runs are the real robot's, on the
  // simulated clock (faster than real time: this test is about the step after theirs).
  const fs::path robot = dir / "robot.sh";
  std::ofstream(robot) << "#!/bin/sh\ncase \" $* \" in *\" --explore adaptive \"*)\n"
                       << "  echo 'adaptive run: simulated crash' >&2; exit 3;;\nesac\n"
                       << "exec " << VFREG_ROBOT << " \"$@\" --clock sim\n";
  fs::permissions(robot, fs::perms::owner_all);
  int code = 0;
  const std::string out =
      run_command(demo_command(dir, "VFREG_DEMO_VFREG_ROBOT=" + robot.string()), &code);
  EXPECT_NE(code, 0) << out;
  EXPECT_NE(out.find("step 'adaptive explorations"), std::string::npos) << out;
  EXPECT_NE(out.find("robot-stage-adaptive exited 3"), std::string::npos) << out;
  EXPECT_NE(out.find("simulated crash"), std::string::npos) << out;  // the log's tail
  EXPECT_TRUE(fs::exists(dir / "work" / "stage_report.json"));  // (the raster runs' step passed)
  // The step ended when the adaptive run failed, not after the user trials it runs beside: of the
  // 12 trials (each leaves a log when it starts) the first few at most had started.
  int trials = 0;
  for (const auto& e : fs::directory_iterator(dir / "work" / "logs"))
    trials += e.path().filename().string().rfind("trial_", 0) == 0 ? 1 : 0;
  EXPECT_LT(trials, 12) << out;
  EXPECT_TRUE(processes_naming(dir.string()).empty()) << "a process outlived the failed demo";
  EXPECT_FALSE(fs::exists(dir / "report" / "report.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vfreg::testing
