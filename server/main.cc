// vfreg-server: the registration server. Runs until SIGINT or SIGTERM, then stops cleanly.

#include <sched.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "vfreg/service/server.hpp"

namespace {

// Signals reach a thread that waits for them, not a handler: the shutdown takes locks.
sigset_t stop_signals() {
  sigset_t s;
  sigemptyset(&s);
  sigaddset(&s, SIGINT);
  sigaddset(&s, SIGTERM);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using vfreg::service::ServerConfig;
  CLI::App app{
      "vfreg-server: Coherent Point Drift registration and virtual-fixture updates over gRPC"};
  ServerConfig c;
  std::string config_file;
  app.add_option("--config", config_file, "TOML file with any of these options (flags win)")
      ->check(CLI::ExistingFile);
  app.add_option("--listen", c.listen, "HOST:PORT to listen on (port 0: any free port)");
  app.add_option("--data-dir", c.data_dir, "Model store (default ~/.local/share/vfreg)");
  app.add_option("--store", c.store,
                 "Shared model store: postgresql://USER@HOST:PORT/DB (replicas); default: the data dir");
  app.add_option("--threads", c.threads, "Threads for registrations (default: cores - 1)");
  app.add_option("--rt-cpu", c.rt_cpu, "Leave this core to vfreg-robot's loops (-1: none)");
  app.add_option("--max-jobs", c.max_jobs, "Registrations running at once");
  app.add_option("--queue-length", c.queue_length, "Jobs waiting beyond those");
  app.add_option("--max-message-mb", c.max_message_mb, "Largest request or response, MiB");
  app.add_option("--log-level", c.log_level, "trace, debug, info, warn, error, off");
  app.add_option("--tls-cert", c.tls_cert, "Server certificate (PEM)");
  app.add_option("--tls-key", c.tls_key, "Server private key (PEM)");
  app.add_option("--client-ca", c.client_ca, "CA of client certificates: mutual TLS");
  app.add_option("--token-file", c.token_file, "Bearer token every call but health must carry");
  app.add_flag("--insecure", c.insecure, "Allow a non-loopback address without TLS");
  app.add_option("--port-file", c.port_file, "Write the bound port here once listening");
  app.add_option("--wide-field-mm", c.wide_field_mm,
                 "Fixture updates: β of the second, wide-field run (mm); 0: one run only");
  try {
    // The file first, so that flags given on the command line override it (CLI11 writes only the
    // options it sees).
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--config" && i + 1 < argc) config_file = argv[i + 1];
      if (a.rfind("--config=", 0) == 0) config_file = a.substr(9);
    }
    if (!config_file.empty() && std::filesystem::is_regular_file(config_file))
      vfreg::service::load_toml(config_file, c);
    app.parse(argc, argv);
    vfreg::service::finalize(c);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "vfreg-server: " << e.what() << "\n";
    return 2;
  }
  const sigset_t signals = stop_signals();
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);  // before any thread starts
  if (c.rt_cpu >= 0) {  // every thread started from here inherits it
    cpu_set_t cpus;  // what this process may use (its cpuset), less the robot's core
    CPU_ZERO(&cpus);
    sched_getaffinity(0, sizeof cpus, &cpus);
    CPU_CLR(c.rt_cpu, &cpus);
    if (CPU_COUNT(&cpus) == 0 || pthread_setaffinity_np(pthread_self(), sizeof cpus, &cpus) != 0)
      std::cerr << "vfreg-server: --rt-cpu " << c.rt_cpu << ": affinity refused; threads on any core\n";
  }
  try {
    vfreg::service::Server server(c);
    if (!c.port_file.empty()) {
      const std::string tmp = c.port_file + ".tmp";
      std::ofstream(tmp) << server.port() << "\n";
      std::rename(tmp.c_str(), c.port_file.c_str());
    }
    std::thread stopper([&] {
      int sig = 0;
      sigwait(&signals, &sig);
      server.shutdown();
    });
    server.wait();
    stopper.join();
  } catch (const std::exception& e) {
    std::cerr << "vfreg-server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
