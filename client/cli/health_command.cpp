// vfreg health: is the server there and serving?

#include <memory>

#include "backend.hpp"
#include "commands.hpp"

namespace vfreg::cli {

Run add_health(CLI::App& app, const GlobalOptions& global) {
  CLI::App* cmd = app.add_subcommand("health", "Check that the --server is up and serving");
  return [&global, cmd]() -> int {
    if (!cmd->parsed()) return -1;
    if (global.server.empty()) throw Failure{kUsage, "health: give --server HOST:PORT"};
    bool serving = false;
    try {
      client::Client c(client_options(global));
      serving = c.health();
    } catch (const client::ClientError& e) {
      throw Failure{e.code() == grpc::StatusCode::INVALID_ARGUMENT ? kUsage : kServerUnreachable,
                    "server " + global.server + ": " + e.what()};
    }
    emit(global, {{"command", "health"}, {"server", global.server}, {"serving", serving}},
         global.server + (serving ? ": SERVING\n" : ": NOT SERVING\n"));
    return serving ? kOk : kServerUnreachable;
  };
}

}  // namespace vfreg::cli
