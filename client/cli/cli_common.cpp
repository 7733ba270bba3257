#include "cli_common.hpp"

#include <fstream>
#include <iostream>

namespace vfreg::cli {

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
