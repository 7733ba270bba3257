// vfreg-robot's loops against the bare clock_nanosleep loop of the same run (`baseline`): each
// loop's lateness p99 as a ratio to the baseline's, its overruns, and its cycle compute time as a
// share of its period, for an `explore` run alone and one while 20k × 20k nonrigid registrations
// run back to back through vfreg-server on the same machine. Then the `full` scenario against the
// server (the whole phantom explored, the update swapped in, the operator tracing it) with the
// VF on and off, the same operator seed; and with streaming=1 (issue 29 item 1) `full` while the
// exploration streams: the raster sending its contacts as a provisional batch every 2 s, and the
// adaptive exploration (a batch and a plan after every touch), both with the VF on.
//
//   robot_under_load [slave=stage] [explore_seconds=40] [full=1] [streaming=1]

#include <sys/wait.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "support/server_process.hpp"
#include "vfreg/client/client.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/blob.hpp"
#include "vfreg/phantom/phantom.hpp"

using namespace vfreg;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

int run(const std::string& cmd) {
  const int status = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

void print_loops(const char* title, const json& s) {
  const double base99 = s["baseline"]["lateness_us"]["p99"].get<double>();
  std::printf("%s: baseline lateness p50 %.0f  p99 %.0f  p99.9 %.0f  max %.0f µs, overruns %ld\n",
              title, s["baseline"]["lateness_us"]["p50"].get<double>(), base99,
              s["baseline"]["lateness_us"]["p999"].get<double>(),
              s["baseline"]["lateness_us"]["max"].get<double>(),
              s["baseline"]["overruns"].get<long>());
  std::printf("  %-11s %7s %9s %9s %10s %11s %9s\n", "loop", "rate", "p99 µs", "p99/base",
              "overruns", "compute", "p99.9 %");
  for (const json& l : s["loops"]) {
    const double period_us = 1e6 / l["rate_hz"].get<double>();
    const double p99 = l["lateness_us"]["p99"].get<double>();
    const double c999 = l["compute_us"]["p999"].get<double>();
    std::printf("  %-11s %7.0f %9.0f %9.2f %10ld %9.1f µs %8.1f%%\n",
                l["name"].get<std::string>().c_str(), l["rate_hz"].get<double>(), p99,
                base99 > 0 ? p99 / base99 : 0.0, l["overruns"].get<long>(), c999,
                100.0 * c999 / period_us);
  }
  std::printf("  watchdog trips %ld, allocations in cycles %s, locks in cycles %s, swaps %ld\n",
              s["watchdog_trips"].get<long>(), s["allocations_in_cycles"].dump().c_str(),
              s["locks_in_cycles"].dump().c_str(), s["fixture_swaps"].get<long>());
}

}  // namespace

int main(int argc, char** argv) {
  const std::string slave = argc > 1 ? argv[1] : "stage";
  const double explore_s = argc > 2 ? std::atof(argv[2]) : 40.0;
  const bool full = argc > 3 ? std::atoi(argv[3]) != 0 : true;
  const bool streaming = argc > 4 ? std::atoi(argv[4]) != 0 : true;
  const fs::path dir = fs::temp_directory_path() / ("vfreg_rload_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  service::testing::ServerProcess server(dir / "data");
  if (server.port() == 0) {
    std::fprintf(stderr, "robot_under_load: the server did not start\n");
    return 1;
  }
  const std::string robot = std::string(VFREG_ROBOT) + " --slave " + slave;
  const std::string explore = robot + " --scenario explore --scan-region 10,10,40,30" +
                              " --scan-spacing 5 --scan-speed 10 --duration-s " +
                              std::to_string(explore_s) + " --stats ";
  int failures = 0;

  // 1. Alone.
  failures += run(explore + (dir / "alone.json").string()) != 0;
  print_loops("explore alone", read_json(dir / "alone.json"));

  // 2. While 20k × 20k nonrigid registrations run through the server back to back.
  const geometry::TriangleMesh mesh = phantom::blob_mesh(5);
  geometry::PointSet Y{geometry::sample_surface(mesh, {.count = 20000, .seed = 1,
                                                       .method = geometry::SamplingMethod::random})
                           .points,
                       {}};
  geometry::PointSet X{phantom::bend_blob(Y.points), {}};
  std::atomic<bool> stop{false};
  std::atomic<int> registrations{0}, iterations{0};
  std::thread load([&] {
    client::ClientOptions co;
    co.target = server.target();
    co.call_timeout_s = 600;
    client::Client cl(co);
    api::RegistrationOptions o;
    o.progress = [&](const api::IterationInfo&) {
      ++iterations;
      return !stop.load();
    };
    while (!stop.load()) {
      try {
        cl.register_points(X, Y, o);
        ++registrations;
      } catch (const std::exception& e) {
        if (!stop.load()) std::fprintf(stderr, "registration: %s\n", e.what());
      }
    }
  });
  while (iterations.load() < 2) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  failures += run(explore + (dir / "loaded.json").string()) != 0;
  const int its = iterations.load();
  stop = true;
  load.join();
  std::printf("\nunder load: %d registration iterations (20k × 20k, nonrigid) ran during it, "
              "%d whole registrations\n", its, registrations.load());
  print_loops("explore under load", read_json(dir / "loaded.json"));

  // 3. full, VF on and off.
  if (full) {
    const phantom::Phantom ph = phantom::make_phantom();
    client::ClientOptions co;
    co.target = server.target();
    std::printf("\nfull (whole phantom, 5 mm lines at 10 mm/s, against the server):\n");
    struct FullRun {
      const char* name;
      const char* vf;
      const char* flags;
    };
    std::vector<FullRun> runs = {{"vf on", "on", ""}, {"vf off", "off", ""}};
    if (streaming) {
      runs.push_back({"batches 2 s", "on", " --batch-s 2"});
      runs.push_back({"adaptive", "on", " --explore adaptive"});
    }
    for (const FullRun& fr : runs) {
      const char* vf = fr.vf;
      std::string tag = fr.name;
      for (char& ch : tag)
        if (ch == ' ') ch = '_';
      const fs::path rep = dir / ("full_" + tag + ".json");
      const fs::path st = dir / ("full_stats_" + tag + ".json");
      // Each run its own model: a batch warm-starts from the model's latest provisional version.
      client::Client(co).create_model("phantom_" + tag, ph.model, ph.curve_digitized,
                                      &ph.laser_scan, api::ModelOptions{});
      failures += run(robot + " --scenario full --server " + server.target() + " --model phantom_" +
                      tag + " --vf " + vf + fr.flags + " --report " + rep.string() + " --stats " +
                      st.string()) != 0;
      const json r = read_json(rep), s = read_json(st);
      std::printf("  %-11s: explore %.1f s (%s), provisional %zu, contacts %d, surface RMS %.3f mm,"
                  " k %.0f N/m (R² %.2f), update %.2f s,"
                  " versions seen %d, trace RMS %.3f mm, completion %.2f s\n",
                  fr.name, r["explore"]["seconds"].get<double>(),
                  r["explore"]["method"].get<std::string>().c_str(),
                  r["explore"].value("provisional", json::array()).size(),
                  r["explore"]["contacts"].get<int>(), r["explore"]["surface_rms_mm"].get<double>(),
                  r["explore"]["stiffness_N_m"].get<double>(),
                  r["explore"]["stiffness_fit_r2"].get<double>(),
                  r["full"]["update_seconds"].get<double>(),
                  r["full"]["fixture_versions_seen"].get<int>(),
                  r["trace"]["tracking_rms_mm"].get<double>(),
                  r["trace"]["completion_time_s"].get<double>());
      print_loops(("  full " + std::string(fr.name)).c_str(), s);
    }
  }
  server.stop(SIGTERM);
  fs::remove_all(dir);
  return failures == 0 ? 0 : 1;
}
