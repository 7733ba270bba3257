// vfreg: the command line for scan tools and people. Local mode runs the engine in process;
// --server HOST:PORT runs the same subcommands on a vfreg-server.

#include <CLI/CLI.hpp>
#include <iostream>
#include <vector>

#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace vfreg::cli;
  CLI::App app{"vfreg: virtual-fixture registration (CPD) for model-mediated telemanipulation"};
  app.fallthrough();  // global options may come before or after the subcommand
  app.require_subcommand(1);
  app.footer(
      "Exit codes: 0 ok, 2 usage, 3 bad input file, 4 registration failed, 5 server unreachable "
      "or busy, 7 --strict and the result's fit check says suspect (its outputs are written).");
  GlobalOptions global;
  app.add_flag("--json", global.json, "Print the report as JSON on stdout");
  app.add_flag("--quiet", global.quiet, "Print nothing but errors");
  app.add_option("--store", global.store, "Model store directory (local mode)");
  bool local = false;
  CLI::Option* local_flag = app.add_flag(
      "--local", local, "Run in process with the model store in --store (the default)");
  app.add_option(
         "--server", global.server,
         "HOST:PORT of a vfreg-server; replicas: IP:P1,IP:P2 or dns:///NAME:PORT (round robin)")
      ->excludes(local_flag);
  app.add_option("--token-file", global.token_file, "Bearer token for a secured server");
  app.add_option("--tls-ca", global.tls_ca, "CA certificate (PEM) of a TLS server");
  const std::vector<Run> commands = {add_register(app, global), add_model(app, global),
                                     add_fixture(app, global),  add_phantom(app, global),
                                     add_eval(app, global),     add_health(app, global)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kOk : kUsage;
  }
  try {
    for (const Run& run : commands) {
      if (const int code = run(); code >= 0) return code;
    }
  } catch (const Failure& f) {
    std::cerr << "vfreg: " << f.what << "\n";
    return f.code;
  } catch (const std::exception& e) {
    std::cerr << "vfreg: " << e.what() << "\n";
    return kRegistrationFailed;
  }
  return kUsage;
}
