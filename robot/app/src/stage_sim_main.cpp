// vfreg-stage-sim: the simulated Cartesian stage behind vfreg's stage protocol (UDP, version 1,
// docs/stage-protocol.md), touching the phantom (or --phantom) placed where vfreg-robot expects
// it. Prints "vfreg-stage-sim: listening on HOST:PORT" once bound, then runs until --duration-s,
// --idle-exit after its client went quiet, SIGINT or SIGTERM. Exit: 0, 2 bad flags or a port taken, 3 bad input file.

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <thread>

#include "stage_server.hpp"
#include "tissue.hpp"

using namespace vfreg::robot;
using namespace vfreg::robot::app;

namespace {
volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"vfreg-stage-sim: a simulated Cartesian stage behind vfreg's stage protocol"};
  StageServerOptions o;
  std::string phantom, placement = "0,0,0";
  double yaw_deg = 0.0, duration_s = 0.0, idle_exit_s = 0.0;
  bool disabled = false, not_homed = false;
  cli.add_option("--listen", o.listen, "HOST:PORT to serve (port 0: ephemeral)");
  cli.add_option("--phantom", phantom, "the deformed tissue mesh (mm); default: the phantom");
  cli.add_option("--placement", placement, "x,y,z offset of the tissue, mm (as vfreg-robot's)");
  cli.add_option("--placement-yaw", yaw_deg, "turn of the tissue about z, degrees");
  cli.add_option("--tissue-stiffness", o.contact.stiffness_N_m, "N/m");
  cli.add_option("--duration-s", duration_s, "exit after this long (0: until a signal)");
  cli.add_option("--idle-exit", idle_exit_s, "exit once a client has been quiet this long (0: never)");
  cli.add_option("--silent-after", o.silent_after_s, "stop sending feedback after this long (tests)");
  cli.add_flag("--disabled", disabled, "start DISABLED (a state command enables it)");
  cli.add_flag("--not-homed", not_homed, "report the stage as not homed");
  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e) == 0 ? 0 : 2;
  }
  std::array<double, 3> offset{};
  if (std::sscanf(placement.c_str(), "%lf,%lf,%lf", &offset[0], &offset[1], &offset[2]) != 3) {
    std::fprintf(stderr, "vfreg-stage-sim: --placement: expected x,y,z\n");
    return 2;
  }
  o.enabled = !disabled;
  o.homed = !not_homed;
  try {
    const Tissue t = load_tissue(phantom, "");
    const vfreg::robot::Placement p = place(t, offset, yaw_deg, o.contact.probe_radius_m);
    o.tissue_m = t.mesh_mm;
    o.tissue_m.vertices = p.to_task(t.mesh_mm.vertices);
    o.tissue_m.vertex_normals.resize(0, 3);
    o.tissue_m.face_normals.resize(0, 3);
  } catch (const InputError& e) {
    std::fprintf(stderr, "vfreg-stage-sim: %s\n", e.what());
    return 3;
  }
  std::unique_ptr<StageServer> server;
  try {
    server = std::make_unique<StageServer>(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfreg-stage-sim: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  server->start();
  std::printf("vfreg-stage-sim: listening on %s\n", server->address().str().c_str());
  std::fflush(stdout);
  const auto t0 = std::chrono::steady_clock::now();
  while (!g_stop && (duration_s <= 0.0 || std::chrono::steady_clock::now() - t0 <
                                              std::chrono::duration<double>(duration_s))) {
    if (idle_exit_s > 0.0 && server->idle_s() > idle_exit_s) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  server->stop();
  const StageServerStats s = server->stats();
  std::fprintf(stderr, "vfreg-stage-sim: %llu commands, %llu malformed, %llu feedback sent, %llu timeouts\n",
               static_cast<unsigned long long>(s.commands), static_cast<unsigned long long>(s.malformed),
               static_cast<unsigned long long>(s.feedback_sent), static_cast<unsigned long long>(s.timeouts));
  return 0;
}
