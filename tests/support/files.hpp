#pragma once
// Files for tests that run whole programs: a fresh folder per test and process, and reading the
// JSON, text and numbers a program wrote.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace vfreg::testing {

// <tmp>/vfreg_<group>_<name>_<pid>, emptied.
inline std::filesystem::path temp_dir(const std::string& group, const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() /
                                  ("vfreg_" + group + "_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The whole file as text (empty when it cannot be read).
inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Whitespace-separated numbers (one per line, as `fixture --out-confidence` writes them).
inline std::vector<double> read_values(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

}  // namespace vfreg::testing
