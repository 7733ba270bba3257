// `vfreg --server HOST:PORT ...` against the real vfreg-server binary: the same subcommands give
// the same output as local mode; fixture watch prints a version another client makes; the exit
// codes and the token.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "flat_patch.hpp"
#include "support/files.hpp"
#include "support/server_process.hpp"
#include "vfreg/geometry/io/io.hpp"

namespace {

namespace fs = std::filesystem;
using vfreg::service::testing::ServerProcess;

struct Outcome {
  int code;
  std::string out;
};

// `errors`: where stderr goes ("&1": with the output).
Outcome vfreg(const std::string& args, const fs::path& dir,
              const std::string& errors = "/dev/null") {
  const fs::path out = dir / "stdout.txt";
  const std::string cmd =
      "timeout 120 " + std::string(VFREG_CLI) + " " + args + " > " + out.string() + " 2>" + errors;
  const int status = std::system(cmd.c_str());
  std::ifstream in(out);
  std::stringstream s;
  s << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, s.str()};
}

// The same text but for numbers with a fraction, which may differ by 1e-3 relative: the two modes
// sum in different thread orders. Integers (counts) must match exactly.
::testing::AssertionResult same_output(const std::string& a, const std::string& b) {
  static const std::regex number(R"(-?\d+\.\d+(e[-+]?\d+)?)");
  auto split = [](const std::string& t, std::vector<double>& values) {
    std::string skeleton;
    std::size_t last = 0;
    for (auto it = std::sregex_iterator(t.begin(), t.end(), number); it != std::sregex_iterator();
         ++it) {
      skeleton += t.substr(last, it->position() - last) + "#";
      values.push_back(std::stod(it->str()));
      last = it->position() + it->length();
    }
    return skeleton + t.substr(last);
  };
  std::vector<double> va, vb;
  if (split(a, va) != split(b, vb) || va.size() != vb.size())
    return ::testing::AssertionFailure() << "\n" << a << "\nvs\n" << b;
  for (std::size_t i = 0; i < va.size(); ++i)
    if (std::abs(va[i] - vb[i]) > 1e-3 * std::max(std::abs(va[i]), std::abs(vb[i])) + 1e-12)
      return ::testing::AssertionFailure() << va[i] << " vs " << vb[i] << " in\n" << a;
  return ::testing::AssertionSuccess();
}

class CliServer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("vfreg_cli_server_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    ASSERT_EQ(vfreg("phantom --out-dir " + dir_.string() + " --seed 4", dir_).code, 0);
    server_ = new ServerProcess(dir_ / "server_data", {"--threads", "2"});
    ASSERT_GT(server_->port(), 0);
  }
  static void TearDownTestSuite() {
    delete server_;
    fs::remove_all(dir_);
  }
  static std::string p(const std::string& name) { return (dir_ / name).string(); }
  static std::string remote() { return " --server " + server_->target(); }
  static std::string local() { return " --store " + p("local_store"); }
  static fs::path dir_;
  static ServerProcess* server_;
};
fs::path CliServer::dir_;
ServerProcess* CliServer::server_ = nullptr;

TEST_F(CliServer, EverySubcommandPrintsWhatLocalModePrints) {
  const std::string create = "model create liver --mesh " + p("model.stl") + " --laser-scan " +
                             p("laser_scan.ply") + " --curve " + p("curve_digitized.mrk.json");
  const Outcome lc = vfreg(create + local(), dir_), rc = vfreg(create + remote(), dir_);
  ASSERT_EQ(lc.code, 0);
  ASSERT_EQ(rc.code, 0);
  EXPECT_TRUE(same_output(rc.out, lc.out));
  for (const char* cmd : {"model list", "model show liver"}) {
    const Outcome l = vfreg(cmd + local(), dir_), r = vfreg(cmd + remote(), dir_);
    EXPECT_EQ(r.code, l.code) << cmd;
    EXPECT_TRUE(same_output(r.out, l.out)) << cmd;
  }
  // The update's report: the same version, counts and result; times differ.
  const std::string update = "fixture update liver --json --scan " + p("exploration.ply");
  const Outcome lu = vfreg(update + " --out-curve " + p("l1.csv") + local(), dir_);
  const Outcome ru = vfreg(update + " --out-curve " + p("r1.csv") + remote(), dir_);
  ASSERT_EQ(lu.code, 0);
  ASSERT_EQ(ru.code, 0) << ru.out;
  const auto lj = nlohmann::json::parse(lu.out), rj = nlohmann::json::parse(ru.out);
  for (const char* k : {"command", "model", "version", "curve_points", "points", "scan_points"})
    EXPECT_EQ(rj[k], lj[k]) << k;
  EXPECT_EQ(rj["stats"]["solver"], lj["stats"]["solver"]);
  EXPECT_EQ(rj["fit_check"]["verdict"], lj["fit_check"]["verdict"]);
  EXPECT_EQ(rj["fit_check"]["verdict"], "ok");
  EXPECT_NEAR(rj["stats"]["iterations"].get<int>(), lj["stats"]["iterations"].get<int>(), 2);
  const auto lcurve = vfreg::geometry::read_curve(p("l1.csv"));
  const auto rcurve = vfreg::geometry::read_curve(p("r1.csv"));
  ASSERT_EQ(rcurve.rows(), lcurve.rows());
  EXPECT_LT((rcurve - lcurve).cwiseAbs().maxCoeff(), 1e-3);  // mm
  // get: the same line (the estimate's summary aside: it follows results 1e-3 mm apart), and
  // the same per-sample error estimates.
  const Outcome lg =
      vfreg("fixture get liver --version 1 --out-confidence " + p("l1.err") + local(), dir_);
  const Outcome rg =
      vfreg("fixture get liver --version 1 --out-confidence " + p("r1.err") + remote(), dir_);
  EXPECT_EQ(rg.code, 0);
  const auto summary_aside = [](const std::string& t) {
    return t.substr(0, t.find(", estimated error"));
  };
  EXPECT_NE(rg.out.find(", estimated error median"), std::string::npos) << rg.out;
  EXPECT_EQ(summary_aside(rg.out), summary_aside(lg.out));
  const auto lerr = vfreg::testing::read_values(p("l1.err")),
             rerr = vfreg::testing::read_values(p("r1.err"));
  ASSERT_EQ(lerr.size(), static_cast<std::size_t>(lcurve.rows()));
  ASSERT_EQ(rerr.size(), lerr.size());
  for (std::size_t i = 0; i < lerr.size(); ++i) EXPECT_NEAR(rerr[i], lerr[i], 0.01) << i;
  EXPECT_EQ(rj["confidence"]["curve_mm"].size(), lerr.size());
  // register, with --apply through the server's Apply.
  const std::string reg = "register --json --mode rigid --fixed " + p("exploration.ply") +
                          " --moving " + p("model_points.ply") + " --apply " + p("curve_model.csv");
  const Outcome lr =
      vfreg(reg + " --out " + p("lm.ply") + " --apply-out " + p("la.csv") + local(), dir_);
  const Outcome rr =
      vfreg(reg + " --out " + p("rm.ply") + " --apply-out " + p("ra.csv") + remote(), dir_);
  ASSERT_EQ(lr.code, 0);
  ASSERT_EQ(rr.code, 0);
  EXPECT_EQ(nlohmann::json::parse(rr.out)["stats"]["transform"],
            nlohmann::json::parse(lr.out)["stats"]["transform"]);
  EXPECT_EQ(nlohmann::json::parse(rr.out)["fit_check"]["verdict"],
            nlohmann::json::parse(lr.out)["fit_check"]["verdict"]);
  EXPECT_LT((vfreg::geometry::read_curve(p("ra.csv")) - vfreg::geometry::read_curve(p("la.csv")))
                .cwiseAbs()
                .maxCoeff(),
            1e-3);
  // Exit codes match too.
  for (const char* cmd : {"model show nosuch", "fixture get liver --version 9",
                          "model create ../x --mesh a.stl --curve c.csv"}) {
    EXPECT_EQ(vfreg(cmd + remote(), dir_).code, vfreg(cmd + local(), dir_).code) << cmd;
  }
  EXPECT_EQ(vfreg("model show nosuch" + remote(), dir_).code, 3);
  EXPECT_EQ(vfreg("health" + remote(), dir_).code, 0);
  EXPECT_EQ(vfreg("model delete liver" + remote(), dir_).code, 0);
  EXPECT_EQ(vfreg("model show liver" + remote(), dir_).code, 3);
}

TEST_F(CliServer, TheFrameCheckRefusesACurveInAnotherFrameUnlessLoosened) {
  // The digitized curve without its laser scan: the server's message and exit 3, no model; a
  // looser bound takes it.
  const std::string create = "model create far --mesh " + p("model.stl") + " --curve " +
                             p("curve_digitized.mrk.json") + remote();
  const Outcome refused = vfreg(create, dir_, "&1");
  EXPECT_EQ(refused.code, 3);
  EXPECT_NE(refused.out.find("curve_digitized: its median distance to the mesh surface is "),
            std::string::npos)
      << refused.out;
  EXPECT_NE(vfreg("model show far" + remote(), dir_).code, 0);
  EXPECT_EQ(vfreg(create + " --max-curve-distance-mm 50", dir_).code, 0);
  EXPECT_EQ(vfreg("model show far" + remote(), dir_).code, 0);
  EXPECT_EQ(vfreg("model delete far" + remote(), dir_).code, 0);
}

TEST_F(CliServer, WatchPrintsAVersionAnotherClientMakes) {
  ASSERT_EQ(vfreg("model create w --mesh " + p("model.stl") + " --curve " + p("curve_model.csv") +
                      remote(),
                  dir_)
                .code,
            0);
  const fs::path watch_out = dir_ / "watch.txt";
  std::thread watcher([&] {
    const std::string cmd = "timeout 120 " + std::string(VFREG_CLI) + remote() +
                            " fixture watch w --count 1 --json > " + watch_out.string();
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  fs::path other = dir_ / "other";
  fs::create_directories(other);
  EXPECT_EQ(vfreg("fixture update w --scan " + p("exploration.ply") + remote(), other).code, 0);
  watcher.join();
  std::ifstream in(watch_out);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  const auto j = nlohmann::json::parse(line);
  EXPECT_EQ(j["command"], "fixture watch");
  EXPECT_EQ(j["model"], "w");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["confidence"]["curve_mm"].size(), j["curve_points"].get<std::size_t>());
  EXPECT_TRUE(j["fit_check"].is_object()) << line;
}

// Two batches of an exploration (--provisional) and the final update: the text and --json say
// which versions are provisional, as update, get and watch print them.
TEST_F(CliServer, ProvisionalVersionsAreMarkedInTextAndJson) {
  ASSERT_EQ(vfreg("model create prov --mesh " + p("model.stl") + " --curve " +
                      p("curve_model.csv") + remote(),
                  dir_)
                .code,
            0);
  const std::string update = "fixture update prov --scan " + p("exploration.ply");
  const Outcome batch = vfreg(update + " --provisional" + remote(), dir_);
  ASSERT_EQ(batch.code, 0);
  EXPECT_NE(batch.out.find("model 'prov' fixture version 1 (provisional): "), std::string::npos)
      << batch.out;
  const Outcome second = vfreg(update + " --provisional --json" + remote(), dir_);
  ASSERT_EQ(second.code, 0);
  EXPECT_EQ(nlohmann::json::parse(second.out)["provisional"], true);
  const Outcome final_update = vfreg(update + " --json" + remote(), dir_);
  ASSERT_EQ(final_update.code, 0);
  EXPECT_EQ(nlohmann::json::parse(final_update.out)["provisional"], false);
  const Outcome got = vfreg("fixture get prov --version 2" + remote(), dir_);
  EXPECT_NE(got.out.find("fixture version 2 (provisional): VF curve"), std::string::npos)
      << got.out;
  const Outcome latest = vfreg("fixture get prov" + remote(), dir_);
  EXPECT_NE(latest.out.find("fixture version 3: VF curve"), std::string::npos) << latest.out;
  const Outcome watched = vfreg("fixture watch prov --count 3 --json" + remote(), dir_);
  ASSERT_EQ(watched.code, 0);
  std::istringstream lines(watched.out);
  std::vector<bool> marks;
  for (std::string line; std::getline(lines, line);)
    marks.push_back(nlohmann::json::parse(line)["provisional"].get<bool>());
  EXPECT_EQ(marks, (std::vector<bool>{true, true, false}));
  EXPECT_EQ(vfreg("model delete prov" + remote(), dir_).code, 0);
}

// Through the server as in process: a suspect version (and Register's result) exits 7 under
// --strict, its outputs written and the version stored, and the stored check is the streamed one.
TEST_F(CliServer, StrictExitsSevenOnASuspectVersion) {
  vfreg::testing::write_flat_patch_files(dir_);
  ASSERT_EQ(vfreg("model create plane --mesh " + p("plane.stl") + " --curve " +
                      p("plane_curve.csv") + remote(),
                  dir_)
                .code,
            0);
  const Outcome strict = vfreg("fixture update plane --strict --json --scan " + p("patch.ply") +
                                   " --out-curve " + p("plane_v1.csv") + remote(),
                               dir_);
  EXPECT_EQ(strict.code, 7) << strict.out;
  EXPECT_TRUE(fs::exists(p("plane_v1.csv")));
  const auto streamed = nlohmann::json::parse(strict.out)["fit_check"];
  EXPECT_EQ(streamed["verdict"], "suspect");
  const Outcome got = vfreg("fixture get plane --version 1 --json" + remote(), dir_);
  EXPECT_EQ(got.code, 0);
  EXPECT_EQ(nlohmann::json::parse(got.out)["fit_check"], streamed);
  EXPECT_EQ(vfreg("model delete plane" + remote(), dir_).code, 0);
  const Outcome reg =
      vfreg("register --mode rigid --strict --json --fixed " + p("patch.ply") + " --moving " +
                p("plane.stl") + " --out " + p("plane_moved.ply") + remote(),
            dir_);
  EXPECT_EQ(reg.code, 7) << reg.out;
  EXPECT_EQ(nlohmann::json::parse(reg.out)["fit_check"]["verdict"], "suspect");
}

TEST(CliServerToken, TheTokenFileIsSentAndAWrongOneIsAUsageError) {
  const fs::path dir =
      fs::temp_directory_path() / ("vfreg_cli_token_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "token") << "sesame\n";
  std::ofstream(dir / "wrong") << "open\n";
  ServerProcess server(dir / "data", {"--token-file", (dir / "token").string()});
  ASSERT_GT(server.port(), 0);
  const std::string at = " --server " + server.target();
  EXPECT_EQ(vfreg("model list" + at, dir).code, 2);
  EXPECT_EQ(vfreg("model list" + at + " --token-file " + (dir / "wrong").string(), dir).code, 2);
  EXPECT_EQ(vfreg("model list" + at + " --token-file " + (dir / "token").string(), dir).code, 0);
  EXPECT_EQ(vfreg("health" + at, dir).code, 0);
  fs::remove_all(dir);
}

}  // namespace
