#pragma once
// What every `vfreg` subcommand shares: global options, exit codes, output and errors.

#include <nlohmann/json.hpp>
#include <string>

namespace vfreg::cli {

// Exit codes scripts rely on.
enum ExitCode : int {
  kOk = 0,
  kUsage = 2,     // bad options
  kBadInput = 3,  // a file that cannot be read or is malformed
  kRegistrationFailed = 4,
  kServerUnreachable = 5,
  kSuspect = 7,  // --strict, and the result's fit check says suspect (every output written)
};

struct GlobalOptions {
  bool json = false;       // print the report to stdout as JSON
  bool quiet = false;      // nothing but errors
  std::string store;       // model store directory (local mode)
  std::string server;      // HOST:PORT of a vfreg-server; empty: local mode
  std::string token_file;  // bearer token for a secured server
  std::string tls_ca;      // CA (PEM) of a TLS server
};

// An error carrying its exit code; main prints "vfreg: <what>" and exits with it.
struct Failure {
  ExitCode code;
  std::string what;
};

// The local model store: --store, else $HOME/.local/share/vfreg. Failure(kUsage) without either.
std::string store_path(const GlobalOptions& g);

// Failure(kUsage) unless `name` is a valid model name.
void require_model_name(const std::string& name);

// Prints the human summary unless quiet, or the JSON report when asked.
void emit(const GlobalOptions& g, const nlohmann::json& report, const std::string& summary);
// Writes a JSON report file; Failure(kBadInput) if it cannot.
void write_report(const std::string& path, const nlohmann::json& report);

}  // namespace vfreg::cli
