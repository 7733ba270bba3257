#include "cli_common.hpp"

#include <cstdlib>
#include <fstream>
#include <iostream>

#include "vfreg/fixture/model_store.hpp"

namespace vfreg::cli {

std::string store_path(const GlobalOptions& g) {
  if (!g.store.empty()) return g.store;
  const char* home = std::getenv("HOME");
  if (!home || !*home)
    throw Failure{kUsage, "--store: no store directory given and HOME is not set"};
  return std::string(home) + "/.local/share/vfreg";
}

void require_model_name(const std::string& name) {
  if (!fixture::valid_model_name(name))
    throw Failure{kUsage,
                  "model name '" + name +
                      "': use 1-64 letters, digits, '_', '-' or '.', not starting with '.'"};
}

void emit(const GlobalOptions& g, const nlohmann::json& report, const std::string& summary) {
  if (g.json) {
    std::cout << report.dump(2) << "\n";
  } else if (!g.quiet) {
    std::cout << summary;
  }
}

void write_report(const std::string& path, const nlohmann::json& report) {
  if (path.empty()) return;
  std::ofstream out(path);
  out << report.dump(2) << "\n";
  out.flush();
  if (!out) throw Failure{kBadInput, path + ": cannot write the report"};
}

}  // namespace vfreg::cli
