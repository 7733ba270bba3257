// vfreg-robot as a whole: the binary links no registration engine; a short explore in simulation
// with zero allocations in cycles; bad configuration → exit 2; a stalled backend → FAULT (exit 6);
// the full scenario against the real server on loopback.

#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <sstream>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "console.hpp"
#include "recording.hpp"
#include "robot_process.hpp"
#include "support/child_process.hpp"
#include "support/command.hpp"
#include "support/files.hpp"
#include "support/cycle_stats.hpp"
#include "support/server_process.hpp"
#include "vfreg/client/client.hpp"
#include "vfreg/geometry/io/io.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/geometry/primitives.hpp"
#include "vfreg/robot/sim/contact.hpp"
#include "scene.hpp"
#include "vfreg/phantom/phantom.hpp"

namespace vfreg::robot::app {
namespace {

namespace fs = std::filesystem;
using vfreg::testing::read_json;
using vfreg::testing::temp_dir;

std::string run(const std::string& cmd, int* code) { return vfreg::testing::run_command(cmd, code); }

using vfreg::testing::expect_no_allocation_or_lock_in_cycles;

TEST(VfregRobot, LinksNeitherTbbNorCholmod) {
  int code = 0;
  const std::string libs = run(std::string("ldd ") + VFREG_ROBOT, &code);
  ASSERT_EQ(code, 0) << libs;
  EXPECT_EQ(libs.find("libtbb"), std::string::npos) << libs;
  EXPECT_EQ(libs.find("libcholmod"), std::string::npos) << libs;
  EXPECT_NE(libs.find("libgrpc"), std::string::npos);  // it does talk to the server
}

TEST(VfregRobot, BadConfigurationExits2NamingTheValue) {
  int code = 0;
  std::string out = run(std::string(VFREG_ROBOT) + " --scenario dance", &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("--scenario"), std::string::npos) << out;
  const fs::path d = temp_dir("robot", "cfg");
  std::ofstream(d / "bad.toml") << "scan_spacing = -1\n";
  out = run(std::string(VFREG_ROBOT) + " --config " + (d / "bad.toml").string(), &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("--scan-spacing"), std::string::npos) << out;
  std::ofstream(d / "unknown.toml") << "spacing = 1\n";
  out = run(std::string(VFREG_ROBOT) + " --config " + (d / "unknown.toml").string(), &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("spacing"), std::string::npos) << out;
  out = run(std::string(VFREG_ROBOT) + " --phantom " + (d / "missing.stl").string(), &code);
  EXPECT_EQ(code, 3) << out;
  out = run(std::string(VFREG_ROBOT) + " --clock moon", &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("--clock: 'moon'"), std::string::npos) << out;
  // Hardware keeps the wall's time: a simulated clock is refused with every hardware backend.
  for (const std::string hw : {" --backend dvrk --dvrk-psm-listen 127.0.0.1:1 --scenario hold",
                               " --backend cartesian --stage 127.0.0.1:1 --scenario hold"}) {
    out = run(std::string(VFREG_ROBOT) + hw + " --clock sim --no-realtime --ready-timeout 1", &code);
    EXPECT_EQ(code, 2) << hw << "\n" << out;
    EXPECT_NE(out.find("--clock sim: only with --backend sim"), std::string::npos) << out;
  }
  // Adaptive exploration plans on the server's provisional versions: no server, no adaptive.
  out = run(std::string(VFREG_ROBOT) + " --explore adaptive", &code);
  EXPECT_EQ(code, 2);
  EXPECT_NE(out.find("--explore adaptive: needs --server"), std::string::npos) << out;
  for (const std::string bad : {" --explore spiral", " --target-error-mm 0", " --explore-budget-s -1",
                                " --batch-s -2"}) {
    out = run(std::string(VFREG_ROBOT) + bad, &code);
    EXPECT_EQ(code, 2) << bad << "\n" << out;
    EXPECT_NE(out.find(bad.substr(1, bad.find(' ', 1) - 1)), std::string::npos) << out;
  }
  std::ofstream(d / "clock.toml") << "backend = \"cartesian\"\nstage = \"127.0.0.1:1\"\nclock = \"sim\"\n";
  out = run(std::string(VFREG_ROBOT) + " --config " + (d / "clock.toml").string() + " --scenario hold", &code);
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("--clock sim"), std::string::npos) << out;
  fs::remove_all(d);
}

// The scan governor's keys: each bad value exits 2 naming its flag; off runs the paper's constant
// speed, and the report says which ran and how long the raster took against its plan.
TEST(VfregRobot, ScanGovernorKeysAreCheckedAndReported) {
  int code = 0;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--scan-governor-min-speed", "0"}, {"--scan-governor-min-speed", "1.5"},
      {"--scan-governor-force", "-1"},    {"--scan-governor-tracking", "0"},
      {"--scan-governor-dead-band", "1"}, {"--scan-governor-arrive", "-1"},
      {"--scan-governor-slow-down", "0"}, {"--scan-governor-speed-up", "nan"}};
  for (const auto& [flag, value] : bad) {
    const std::string out = run(VFREG_ROBOT " --clock sim " + flag + " " + value, &code);
    EXPECT_EQ(code, 2) << flag << " " << value << "\n" << out;
    EXPECT_NE(out.find(flag), std::string::npos) << out;
  }
  const fs::path d = temp_dir("robot", "governor");
  for (const std::string on : {"on", "off"}) {
    const std::string out =
        run(std::string(VFREG_ROBOT) + " --clock sim --slave stage --scenario explore" +
                " --scan-region 10,10,30,20 --scan-spacing 5 --scan-speed 30 --scan-governor " +
                on + " --report " + (d / "report.json").string(),
            &code);
    ASSERT_EQ(code, 0) << out;
    const nlohmann::json r = read_json(d / "report.json")["explore"];
    EXPECT_EQ(r["scan_governor"].get<bool>(), on == "on");
    EXPECT_TRUE(r["completed"].get<bool>());
    const double raster = r["raster_s"].get<double>(), plan = r["plan_s"].get<double>();
    if (on == "off") {
      EXPECT_NEAR(raster, plan, 0.01);  // constant speed: the plan's time
    } else {
      EXPECT_GT(raster, plan);  // 30 mm/s is past the stage's 20 mm/s cap
    }
  }
  fs::remove_all(d);
}

// On the simulated clock a trial is a function of its inputs: the same operator seed gives the
// same trace to the last digit, another seed another trace. (What the speed-up is: RESULTS.md.)
TEST(VfregRobot, SimulatedClockMakesATraceReproducibleToTheLastDigit) {
  const fs::path d = temp_dir("robot", "sim_trace");
  auto trace = [&](int seed, const std::string& tag) {
    int code = 0;
    const std::string report = (d / (tag + ".json")).string();
    const std::string out = run(std::string(VFREG_ROBOT) + " --clock sim --scenario trace --no-realtime" +
                                    " --operator-seed " + std::to_string(seed) + " --report " + report +
                                    " --stats " + (d / (tag + "_stats.json")).string(),
                                &code);
    EXPECT_EQ(code, 0) << out;
    const nlohmann::json r = read_json(report);
    expect_no_allocation_or_lock_in_cycles(read_json(d / (tag + "_stats.json")));
    return r;
  };
  const nlohmann::json a = trace(7, "a"), b = trace(7, "b"), c = trace(8, "c");
  ASSERT_TRUE(a["trace"]["completed"].get<bool>()) << a.dump();
  EXPECT_EQ(a["trace"]["tracking_rms_mm"].get<double>(), b["trace"]["tracking_rms_mm"].get<double>());
  EXPECT_EQ(a["trace"]["completion_time_s"].get<double>(), b["trace"]["completion_time_s"].get<double>());
  EXPECT_EQ(a["trace"]["samples"], b["trace"]["samples"]);
  EXPECT_EQ(a["loop_time_s"].get<double>(), b["loop_time_s"].get<double>());
  EXPECT_NE(a["trace"]["tracking_rms_mm"].get<double>(), c["trace"]["tracking_rms_mm"].get<double>());
  EXPECT_LT(a["trace"]["tracking_rms_mm"].get<double>(), 3.0);
  fs::remove_all(d);
}

TEST(VfregRobot, ExploresThePhantomUnderForceControlWithoutAllocatingInCycles) {
  const fs::path d = temp_dir("robot", "explore");
  int code = 0;
  const std::string out =
      run(std::string(VFREG_ROBOT) + " --clock sim --slave stage --scenario explore --scan-region 10,10,30,20" +
              " --scan-spacing 5 --scan-speed 10 --duration-s 60 --out-scan " +
              (d / "scan.ply").string() + " --stats " + (d / "stats.json").string() +
              " --report " + (d / "report.json").string() + " --record " + (d / "rec.csv").string(),
          &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json r = read_json(d / "report.json"), s = read_json(d / "stats.json");
  EXPECT_GT(r["explore"]["contacts"].get<int>(), 50);
  EXPECT_NEAR(r["explore"]["contact_force_mean_N"].get<double>(), 0.7, 0.05);
  EXPECT_LT(r["explore"]["surface_rms_mm"].get<double>(), 0.3);  // at the unloaded surface
  EXPECT_EQ(s["loops"].size(), 6u);
  for (const auto& l : s["loops"]) EXPECT_GT(l["cycles"].get<long>(), 1000) << l["name"];
  EXPECT_GT(s["baseline"]["cycles"].get<long>(), 1000);
  expect_no_allocation_or_lock_in_cycles(s);
  EXPECT_EQ(s["watchdog_trips"].get<long>(), 0);
  EXPECT_TRUE(fs::file_size(d / "scan.ply") > 1000);
  fs::remove_all(d);
}

// The whole process stopped for 300 ms, six times (SIGSTOP, SIGCONT), as a hypervisor pauses the
// whole VM: every thread resumes together, the watchdog perhaps first. A real run: that silence is
// the machine's, no loop stopped, and the hold ends cleanly (it used to end in FAULT, loop_stopped).
// The paused time is loop time (the operator's and the records' clock): it once was not, and a
// trace after stalls began with the simulated hand that far along its path.
TEST(VfregRobot, PausesOfTheWholeMachineAreNotALoopStopping) {
  const fs::path d = temp_dir("robot", "pause");
  const std::string stats = (d / "stats.json").string(), report = (d / "report.json").string(),
                    log = (d / "log.txt").string();
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execl(VFREG_ROBOT, VFREG_ROBOT, "--scenario", "hold", "--duration-s", "6", "--no-realtime",
            "--stats", stats.c_str(), "--report", report.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wall time from the loops' start (the line saying how they were scheduled), not the process's:
  // a sanitizer build's start-up alone takes a second or more.
  const auto spawned = std::chrono::steady_clock::now();
  auto started = [&] { return vfreg::testing::read_text(log).find("scenario hold") != std::string::npos; };
  while (!started() && std::chrono::steady_clock::now() - spawned < std::chrono::seconds(60))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (!started()) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    FAIL() << "the loops never started: " << vfreg::testing::read_text(log);
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  for (int i = 0; i < 6; ++i) {
    ::kill(pid, SIGSTOP);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, SIGCONT);
    std::this_thread::sleep_for(std::chrono::milliseconds(400));
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string out = vfreg::testing::read_text(log);
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 0) << out;
  const nlohmann::json s = read_json(d / "stats.json");
  EXPECT_EQ(s["watchdog_trips"].get<long>(), 0) << out;
  EXPECT_EQ(s["fault"]["reason"].get<std::string>(), "none") << out;
  // One clock, the loops' nominal time, paused deadlines included: the 6 s hold took about 6 s of
  // wall time from the loops' start (not 6 s plus the 1.8 s paused), and about 1.8 s of it ran no
  // cycle.
  EXPECT_LT(wall_s, 7.0) << out;
  EXPECT_GT(read_json(report)["loop_time_s"].get<double>() -
                vfreg::testing::loop_cycles(s, "master_mlc") / 500.0,
            1.5)
      << s.dump();
  fs::remove_all(d);
}

// The real server on an ephemeral loopback port with a model "phantom" of the phantom vfreg-robot
// touches by default, and a client of it: what the `full` tests run vfreg-robot against.
struct PhantomServer {
  explicit PhantomServer(const fs::path& dir, std::vector<std::string> server_args = {})
      : server(dir / "data", std::move(server_args)), client(options(server)) {
    if (server.port() > 0)
      client.create_model("phantom", ph.model, ph.curve_digitized, &ph.laser_scan, {});
  }
  static client::ClientOptions options(const service::testing::ServerProcess& s) {
    client::ClientOptions o;
    o.target = s.target();
    return o;
  }
  service::testing::ServerProcess server;
  phantom::Phantom ph = phantom::make_phantom();
  client::Client client;
};

// `full` against the real server on an ephemeral loopback port, on the simulated clock: explore
// (the whole phantom on lines 10 mm apart, to keep the test short), upload, the server's update
// swapped in between two cycles, a trace on it. Counts and flags are asserted; the accuracy figures
// belong to perf/ (RESULTS.md). The swap on the wall clock while the loops run is the demo's
// (tests/scripts), under the load of the server and three robots.
TEST(VfregRobot, FullScenarioSwapsInTheServersUpdateWhileRunningAndTracesIt) {
  const fs::path d = temp_dir("robot", "full");
  PhantomServer ps(d);
  ASSERT_GT(ps.server.port(), 0);
  const phantom::Phantom& ph = ps.ph;
  const service::testing::ServerProcess& server = ps.server;
  client::Client& cl = ps.client;
  int code = 0;
  const std::string out =
      run(std::string(VFREG_ROBOT) + " --clock sim --slave stage --scenario full --server " + server.target() +
              " --model phantom --scan-spacing 10 --scan-speed 25" +
              " --operator-speed 10 --duration-s 150 --out-scan " + (d / "scan.ply").string() +
              " --stats " + (d / "stats.json").string() + " --report " +
              (d / "report.json").string() + " --record " + (d / "rec.csv").string(),
          &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json r = read_json(d / "report.json"), s = read_json(d / "stats.json");
  EXPECT_GT(r["explore"]["contacts"].get<int>(), 100);
  EXPECT_EQ(r["full"]["uploaded_version"].get<int>(), 1);
  EXPECT_GE(r["full"]["fixture_versions_seen"].get<int>(), 1);
  EXPECT_GT(r["full"]["update_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(r["trace"]["completed"].get<bool>());
  EXPECT_EQ(r["trace"]["fixture_version"].get<int>(), 1);  // traced on the update
  EXPECT_LT(r["trace"]["tracking_rms_mm"].get<double>(), 3.0);  // ~1 mm; a wrong frame is > 5
  EXPECT_GE(s["fixture_swaps"].get<long>(), 2);  // the a-priori model, then version 1
  expect_no_allocation_or_lock_in_cycles(s);
  EXPECT_EQ(s["watchdog_trips"].get<long>(), 0);
  // The loops ran across the swap: cycles on version 0, then on version 1, nothing between.
  const std::vector<RecordSample> rec = read_recording((d / "rec.csv").string());
  std::size_t first_v1 = rec.size();
  for (std::size_t i = 0; i < rec.size(); ++i)
    if (rec[i].fixture_version == 1) {
      first_v1 = i;
      break;
    }
  ASSERT_LT(first_v1, rec.size());
  ASSERT_GT(first_v1, 0u);
  EXPECT_EQ(rec[first_v1 - 1].fixture_version, 0);
  EXPECT_NEAR(rec[first_v1].time - rec[first_v1 - 1].time, 0.002, 0.0015);  // no cycle skipped
  EXPECT_EQ(cl.model_info("phantom").versions, 1);
  // What it writes is in the phantom's own frame, mm: on the deformed tissue there.
  const geometry::MeshClosestPoint surface(ph.deformed_mesh());
  const geometry::PointSet scan = geometry::read_point_set((d / "scan.ply").string());
  ASSERT_EQ(scan.points.rows(), r["explore"]["contacts"].get<int>());
  double sq = 0.0;
  for (Eigen::Index i = 0; i < scan.points.rows(); ++i)
    sq += std::pow(surface.closest(scan.points.row(i).transpose()).distance, 2);
  EXPECT_LT(std::sqrt(sq / scan.points.rows()), 0.3);
  if (HasFailure()) {  // what the run said, for a failure seen once in many
    std::printf("report: %s\nstats: %s\n%s\n", r.dump().c_str(), s.dump().c_str(), out.c_str());
    return;
  }
  fs::remove_all(d);
}

// The fixture versions the loops rendered, in the order they came (from the recording; -1: none yet).
std::vector<int> rendered_versions(const fs::path& recording) {
  std::vector<int> v;
  for (const RecordSample& r : read_recording(recording.string()))
    if (r.fixture_version >= 0 && (v.empty() || v.back() != r.fixture_version))
      v.push_back(r.fixture_version);
  return v;
}

// `full --explore adaptive` against the real server (issue 29): a coarse seed raster, then touches chosen
// on the provisional versions the server warm-starts from each batch, until the stop rule; then
// the final update from every contact, swapped in and traced. The provisional versions are marked
// so on the server and are never rendered: the loops go from the a-priori model straight to the
// final version. Each touch reached the loops through start_scan, with no allocation in a cycle.
TEST(VfregRobot, AdaptiveExplorationPlansOnProvisionalVersionsAndRendersOnlyTheFinalOne) {
  const fs::path d = temp_dir("robot", "adaptive");
  // One registration thread: the sums, and so the planner's choices, in one order on any machine.
  PhantomServer ps(d, {"--threads", "1"});
  ASSERT_GT(ps.server.port(), 0);
  const service::testing::ServerProcess& server = ps.server;
  client::Client& cl = ps.client;
  int code = 0;
  const std::string out =
      run(std::string(VFREG_ROBOT) + " --clock sim --slave stage --scenario full --server " +
              server.target() + " --model phantom --explore adaptive --explore-budget-s 90" +
              " --scan-speed 10 --operator-speed 10 --duration-s 300 --out-scan " +
              (d / "scan.ply").string() + " --stats " + (d / "stats.json").string() +
              " --report " + (d / "report.json").string() + " --record " + (d / "rec.csv").string(),
          &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json r = read_json(d / "report.json"), s = read_json(d / "stats.json");
  const nlohmann::json& e = r["explore"];
  EXPECT_EQ(e["method"], "adaptive");
  EXPECT_GE(e["touches"].get<int>(), 2);  // the coarse seed raster and at least one planned touch
  const std::string why = e["stop_reason"];
  EXPECT_TRUE(why == "target" || why == "budget" || why == "region_exhausted") << why;
  EXPECT_LE(e["seconds"].get<double>(), 90.0 + 1e-6);  // no touch started past the budget
  EXPECT_GT(e["path_mm"].get<double>(), 40.0);
  EXPECT_GT(e["predicted_error_mm"].get<double>(), 0.0);
  if (why == "target") {
    EXPECT_LE(e["predicted_error_mm"].get<double>(), 0.5);
  }
  ASSERT_GE(e["provisional"].size(), 2u);
  int last = 0;
  for (const auto& row : e["provisional"]) {
    const int v = row["version"].get<int>();
    EXPECT_GT(v, last);
    last = v;
    EXPECT_TRUE(cl.get_fixture("phantom", v).provisional) << v;
    EXPECT_GE(row["settled_error_mm"].get<double>(), row["predicted_error_mm"].get<double>());
    EXPECT_GT(row["true_error_mm"].get<double>(), 0.0);
  }
  const int final_version = r["full"]["uploaded_version"].get<int>();
  EXPECT_EQ(r["full"]["update"], "done");
  EXPECT_GT(final_version, last);
  EXPECT_FALSE(cl.get_fixture("phantom", final_version).provisional);
  EXPECT_EQ(r["trace"]["fixture_version"].get<int>(), final_version);
  EXPECT_EQ(rendered_versions(d / "rec.csv"), (std::vector<int>{0, final_version}));
  expect_no_allocation_or_lock_in_cycles(s);
  EXPECT_EQ(s["watchdog_trips"].get<long>(), 0);
  const geometry::PointSet scan = geometry::read_point_set((d / "scan.ply").string());
  EXPECT_EQ(scan.points.rows(), e["contacts"].get<int>());
  if (HasFailure()) {
    std::printf("report: %s\n%s\n", r.dump().c_str(), out.c_str());
    return;
  }
  fs::remove_all(d);
}

// The raster with --batch-s streams its contacts as provisional batches while it scans (on the
// simulated clock the loops run on meanwhile, so how many come depends on the machine): each
// provisional, none rendered, the exploration's final version the only update the loops see.
TEST(VfregRobot, RasterStreamsProvisionalBatchesWhileItScans) {
  const fs::path d = temp_dir("robot", "batches");
  PhantomServer ps(d);
  ASSERT_GT(ps.server.port(), 0);
  const service::testing::ServerProcess& server = ps.server;
  client::Client& cl = ps.client;
  int code = 0;
  const std::string out =
      run(std::string(VFREG_ROBOT) + " --clock sim --slave stage --scenario full --server " +
              server.target() + " --model phantom --scan-spacing 10 --scan-speed 25 --batch-s 2" +
              " --operator-speed 10 --duration-s 150 --stats " + (d / "stats.json").string() +
              " --report " + (d / "report.json").string() + " --record " + (d / "rec.csv").string(),
          &code);
  ASSERT_EQ(code, 0) << out;
  const nlohmann::json r = read_json(d / "report.json"), s = read_json(d / "stats.json");
  EXPECT_EQ(r["explore"]["method"], "raster");
  EXPECT_GE(r["explore"]["batches"].get<int>(), 1);
  const int final_version = r["full"]["uploaded_version"].get<int>();
  EXPECT_EQ(final_version, r["explore"]["batches"].get<int>() + 1);  // each batch made one
  for (int v = 1; v < final_version; ++v) EXPECT_TRUE(cl.get_fixture("phantom", v).provisional);
  EXPECT_FALSE(cl.get_fixture("phantom", final_version).provisional);
  EXPECT_EQ(rendered_versions(d / "rec.csv"), (std::vector<int>{0, final_version}));
  expect_no_allocation_or_lock_in_cycles(s);
  if (HasFailure()) {
    std::printf("report: %s\n%s\n", r.dump().c_str(), out.c_str());
    return;
  }
  fs::remove_all(d);
}

// A signal in the middle of `full`'s exploration: the scan stops where it is, nothing is
// uploaded, and the process leaves through its safe stop at once (not after the update's wait).
TEST(VfregRobot, SigtermDuringFullsExplorationStopsAtOnceAndUploadsNothing) {
  const fs::path d = temp_dir("robot", "full_sigterm");
  service::testing::ServerProcess server(d / "data");
  ASSERT_GT(server.port(), 0);
  const phantom::Phantom ph = phantom::make_phantom();
  client::ClientOptions co;
  co.target = server.target();
  client::Client cl(co);
  cl.create_model("phantom", ph.model, ph.curve_digitized, &ph.laser_scan, {});
  vfreg::testing::ChildProcess robot(std::string(VFREG_ROBOT) + " --slave stage --scenario full --server " +
                                         server.target() + " --model phantom --no-realtime --stats " +
                                         (d / "stats.json").string() + " --report " +
                                         (d / "report.json").string(),
                                     d / "out.log");
  ASSERT_TRUE(robot.wait_for_output("scan plan", 30.0)) << robot.output();
  std::this_thread::sleep_for(std::chrono::seconds(2));  // scanning now
  const auto t0 = std::chrono::steady_clock::now();
  robot.signal(SIGTERM);
  ASSERT_EQ(robot.wait(30.0), 0) << robot.output();
  const double to_exit = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_LT(to_exit, 10.0) << robot.output();
  const nlohmann::json r = read_json(d / "report.json"), s = read_json(d / "stats.json");
  EXPECT_EQ(r["full"]["update"], "not sent (signal)");
  EXPECT_EQ(s["safe_stop"]["reason"], "signal");
  EXPECT_TRUE(s["safe_stop"]["confirmed"].get<bool>());
  EXPECT_EQ(cl.model_info("phantom").versions, 0);
  fs::remove_all(d);
}

// A server that answers but has no such model: the link gives up, the scenario does not start,
// the report says why (exit 1), on either clock.
TEST(VfregRobot, AModelTheServerDoesNotHaveEndsWithNoFixture) {
  const fs::path d = temp_dir("robot", "no_model");
  service::testing::ServerProcess server(d / "data");
  ASSERT_GT(server.port(), 0);
  for (const char* clock : {"sim", "wall"}) {
    int code = 0;
    const std::string out = run(std::string(VFREG_ROBOT) + " --clock " + clock +
                                    " --scenario trace --no-realtime --server " + server.target() +
                                    " --model kidney --report " + (d / "report.json").string(),
                                &code);
    EXPECT_EQ(code, 1) << clock << "\n" << out;
    const nlohmann::json r = read_json(d / "report.json");
    EXPECT_NE(r["error"].get<std::string>().find("no fixture"), std::string::npos) << r.dump();
    EXPECT_NE(r["error"].get<std::string>().find("kidney"), std::string::npos) << r.dump();
    EXPECT_FALSE(r.contains("trace")) << r.dump();
    EXPECT_EQ(r["fault"], "none");
  }
  fs::remove_all(d);
}

TEST(VfregRobot, UnreachableServerExits5) {
  int code = 0;
  const std::string out = run(std::string(VFREG_ROBOT) +
                                  " --scenario trace --server 127.0.0.1:1 --model m --duration-s 5",
                              &code);
  EXPECT_EQ(code, 5) << out;
  EXPECT_NE(out.find("127.0.0.1:1"), std::string::npos) << out;
}

ProcessOptions small_world(rt::ClockKind clock = rt::ClockKind::wall) {
  ProcessOptions o;
  o.psm = false;
  o.realtime = false;
  o.clock = clock;
  geometry::HeightFieldOptions h;
  h.size_x = h.size_y = 0.06;
  h.cells_x = h.cells_y = 6;
  o.tissue_task_m = geometry::make_height_field([](double, double) { return -0.01; }, h);
  return o;
}

// Runs the simulated clock in 10 ms steps until `done` or `cap_s` of loop time.
template <class Done>
void advance_until(RobotProcess& robot, double cap_s, Done&& done) {
  while (!done() && robot.loop_time() < cap_s) robot.advance(0.010);
}

// The scan fits the tissue's stiffness on its approach (one it was not told, and not the
// fallback's 500 N/m) on a plane tilted 20°, and records contacts at the unloaded surface.
class ScanOnTiltedTissue : public ::testing::TestWithParam<bool> {};

TEST_P(ScanOnTiltedTissue, FitsTheStiffnessAndRecordsTheUnloadedSurface) {
  ProcessOptions o;
  o.psm = GetParam();
  o.realtime = false;
  const Vec3 n(std::sin(20 * M_PI / 180), 0.0, std::cos(20 * M_PI / 180));
  const Vec3 c(0.0, 0.0, -0.012);
  o.tissue_task_m = robot::testing::plane_through(c, n, 0.06);
  o.tissue_top_z_m = o.tissue_task_m.vertices.col(2).maxCoeff();
  o.contact.stiffness_N_m = 300.0;
  o.scan.floor_z_m = o.tissue_task_m.vertices.col(2).minCoeff() - 0.003;
  geometry::Points refs(3, 3);
  refs << -0.006, -0.004, 0, 0.006, -0.004, 0, 0.006, 0.004, 0;
  RasterOptions ro;
  ro.line_spacing_m = 0.004;
  ro.speed_m_s = 0.01;
  o.plan = plan_raster(refs, ro);
  o.clock = rt::ClockKind::sim;
  RobotProcess robot(std::move(o));
  robot.start();
  robot.send({Command::Kind::behavior, Behavior::scan, Vec3::Zero()});
  std::vector<ContactSample> contacts;
  std::vector<RecordSample> records;
  advance_until(robot, 40.0, [&] {
    robot.drain(&contacts, &records);
    return robot.status().scan_phase == ScanPhase::done || robot.fault().tripped();
  });
  const TeleOpStatus st = robot.status();
  robot.stop();
  robot.drain(&contacts, &records);
  ASSERT_EQ(st.scan_phase, ScanPhase::done) << rt::to_string(robot.fault().reason());
  EXPECT_TRUE(st.stiffness_estimated) << "R² " << st.stiffness_fit_r2;
  EXPECT_NEAR(st.stiffness_N_m, 300.0, 30.0) << "R² " << st.stiffness_fit_r2;
  ASSERT_GT(contacts.size(), 20u);
  double sq = 0.0;
  for (const ContactSample& s : contacts) sq += std::pow(n.dot(s.point - c), 2);
  EXPECT_LT(std::sqrt(sq / contacts.size()), 1.5e-4);  // 0.7 N on 300 N/m indents 2.3 mm
}

INSTANTIATE_TEST_SUITE_P(Slaves, ScanOnTiltedTissue, ::testing::Values(false, true),
                         [](const auto& i) { return i.param ? "Psm" : "Stage"; });

// A scan whose start has no tissue under it: the approach reaches the floor, lifts off and the
// scan ends, saying so — it does not wait at the floor for ever.
TEST(RobotProcess, ScanWithNoTissueUnderItsStartEndsAndSaysSo) {
  ProcessOptions o;
  o.psm = false;
  o.realtime = false;
  // A 2 cm patch 10 cm away from the plan, its top 12 mm below the stage; the floor (which the
  // free-space approach reaches slowly) 2 mm under the scan's start, 10 mm above that top.
  o.tissue_task_m = robot::testing::plane_through(Vec3(0.1, 0.0, -0.012), Vec3::UnitZ(), 0.02);
  o.tissue_top_z_m = -0.012;
  o.scan.floor_z_m = -0.004;
  geometry::Points refs(3, 3);
  refs << -0.006, -0.004, 0, 0.006, -0.004, 0, 0.006, 0.004, 0;
  RasterOptions ro;
  ro.line_spacing_m = 0.004;
  o.plan = plan_raster(refs, ro);
  o.clock = rt::ClockKind::sim;
  RobotProcess robot(std::move(o));
  robot.start();
  robot.send({Command::Kind::behavior, Behavior::scan, Vec3::Zero()});
  advance_until(robot, 30.0,
                [&] { return robot.status().scan_phase == ScanPhase::done || robot.fault().tripped(); });
  const TeleOpStatus st = robot.status();
  robot.stop();
  std::vector<ContactSample> contacts;
  robot.drain(&contacts, nullptr);
  EXPECT_EQ(st.scan_phase, ScanPhase::done) << rt::to_string(robot.fault().reason());
  EXPECT_TRUE(st.scan_missed_tissue);
  EXPECT_TRUE(contacts.empty());
  EXPECT_GT(st.slave_p.z(), -0.004 + 0.005);  // lifted off the floor
}

// A device whose data stop moving trips its loop's freshness check (on the simulated clock: at
// the same cycle every run). A loop that stops is the watchdog's, on the wall clock (below).
TEST(RobotProcess, StalledBackendTripsTheFreshnessCheckIntoFault) {
  RobotProcess robot(small_world(rt::ClockKind::sim));
  robot.start();
  robot.advance(0.3);
  EXPECT_FALSE(robot.fault().tripped()) << rt::to_string(robot.fault().reason());
  robot.stall_slave(true);
  robot.advance(0.3);
  EXPECT_TRUE(robot.fault().tripped());
  EXPECT_EQ(robot.fault().reason(), rt::FaultReason::stale_slave);
  EXPECT_EQ(robot.status().behavior, Behavior::safe);
  robot.stop();
}

TEST(RobotProcess, FrozenLoopTripsTheWatchdog) {
  RobotProcess robot(small_world());
  robot.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  robot.freeze_slave_thread(true);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  EXPECT_TRUE(robot.fault().tripped());
  EXPECT_EQ(robot.fault().reason(), rt::FaultReason::loop_stopped);
  robot.freeze_slave_thread(false);
  robot.stop();
}


// The console: behaviours by name, a FAULT left only by `clear`, status, quit; lines from a pipe
// as they come, the last one without its newline.
TEST(Console, SwitchesBehavioursAndClearsAFaultOnlyWhenTold) {
  RobotProcess robot(small_world(rt::ClockKind::sim));
  robot.start();
  std::ostringstream out;
  auto behavior_becomes = [&](Behavior b) {
    advance_until(robot, 1.0, [&] { return robot.status().behavior == b; });
    return robot.status().behavior == b;
  };
  EXPECT_TRUE(console_command(robot, "follow", out));
  EXPECT_TRUE(behavior_becomes(Behavior::follow));
  EXPECT_TRUE(console_command(robot, "scan", out));  // no plan here: refused, said so
  EXPECT_NE(out.str().find("no scan plan"), std::string::npos) << out.str();
  EXPECT_TRUE(console_command(robot, "clear", out));
  EXPECT_NE(out.str().find("no fault"), std::string::npos);
  robot.stall_slave(true);
  robot.advance(0.3);
  ASSERT_TRUE(robot.fault().tripped());
  EXPECT_TRUE(behavior_becomes(Behavior::safe));
  robot.stall_slave(false);
  EXPECT_TRUE(console_command(robot, "follow", out));  // still FAULT: the safe state holds
  robot.advance(0.1);
  EXPECT_EQ(robot.status().behavior, Behavior::safe);
  EXPECT_TRUE(console_command(robot, "status", out));
  EXPECT_NE(out.str().find("fault stale_slave"), std::string::npos) << out.str();
  EXPECT_TRUE(console_command(robot, "clear", out));
  EXPECT_FALSE(robot.fault().tripped());
  EXPECT_TRUE(behavior_becomes(Behavior::hold));
  EXPECT_TRUE(console_command(robot, "dance", out));
  EXPECT_NE(out.str().find("commands: hold follow"), std::string::npos);
  EXPECT_FALSE(console_command(robot, "quit", out));
  robot.stop();

  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  LineReader lines(fds[0]);
  EXPECT_FALSE(lines.next());  // nothing yet: returns at once
  ASSERT_EQ(::write(fds[1], "vf\nsta", 6), 6);
  EXPECT_EQ(lines.next(), "vf");
  EXPECT_FALSE(lines.next());  // half a line waits for the rest
  ASSERT_EQ(::write(fds[1], "tus", 3), 3);
  ::close(fds[1]);
  EXPECT_EQ(lines.next(), "status");
  EXPECT_FALSE(lines.next());
  EXPECT_TRUE(lines.ended());
  ::close(fds[0]);
}

}  // namespace
}  // namespace vfreg::robot::app
