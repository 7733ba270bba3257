#pragma once
// The PostgreSQL server of the tests: scripts/test-postgres, started once by the ctest fixture
// `postgres` (its directory in VFREG_TEST_PG_DIR), or privately by a test that kills and restarts
// its own. Each test works in a database of its own, made here.

#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace vfreg::testing {

inline std::string postgres_script() {
  return std::string(VFREG_SOURCE_DIR) + "/scripts/test-postgres";
}

// Runs `scripts/test-postgres CMD DIR [ARG]`; throws if it fails.
inline void postgres(const std::string& cmd, const std::filesystem::path& dir,
                     const std::string& arg = "") {
  const std::string line = postgres_script() + " " + cmd + " " + dir.string() +
                           (arg.empty() ? "" : " " + arg) + " >/dev/null";
  if (std::system(line.c_str()) != 0) throw std::runtime_error("failed: " + line);
}

// The URI of database `db` on the server in `dir` (libpq: Unix socket in dir).
inline std::string postgres_uri(const std::filesystem::path& dir, const std::string& db) {
  const std::string line = postgres_script() + " uri " + dir.string() + " " + db;
  FILE* p = ::popen(line.c_str(), "r");
  if (!p) throw std::runtime_error("popen failed: " + line);
  char buf[512] = {};
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  ::pclose(p);
  std::string uri = got ? buf : "";
  while (!uri.empty() && (uri.back() == '\n' || uri.back() == '\r')) uri.pop_back();
  if (uri.empty()) throw std::runtime_error("no URI from: " + line);
  return uri;
}

// The shared server's directory (the ctest fixture); empty when not run under it.
inline std::filesystem::path shared_postgres_dir() {
  const char* d = std::getenv("VFREG_TEST_PG_DIR");
  return d ? d : "";
}

// A new, empty database on the server in `dir`; returns its URI. Names are unique per process.
inline std::string fresh_database(const std::filesystem::path& dir, const std::string& stem) {
  static std::atomic<int> count{0};
  const std::string db = stem + "_" + std::to_string(::getpid()) + "_" + std::to_string(++count);
  const std::string line = "psql -q -X -v ON_ERROR_STOP=1 '" + postgres_uri(dir, "postgres") +
                           "' -c 'CREATE DATABASE " + db + "' >/dev/null";
  if (std::system(line.c_str()) != 0) throw std::runtime_error("failed: " + line);
  return postgres_uri(dir, db);
}

// A PostgreSQL server of a test's own, in `dir`, for tests that kill and restart it (the shared
// one must not be disturbed): started here, stopped and removed when this goes.
class PrivatePostgres {
 public:
  explicit PrivatePostgres(std::filesystem::path dir) : dir_(std::move(dir)) {
    postgres("start", dir_);
  }
  ~PrivatePostgres() {
    try {
      postgres("stop", dir_);
    } catch (const std::exception&) {
    }
  }
  PrivatePostgres(const PrivatePostgres&) = delete;
  PrivatePostgres& operator=(const PrivatePostgres&) = delete;
  void kill() { postgres("kill", dir_); }        // immediate: as a crash
  void restart() { postgres("restart", dir_); }  // after kill
  std::string fresh_database(const std::string& stem) const {
    return vfreg::testing::fresh_database(dir_, stem);
  }

 private:
  std::filesystem::path dir_;
};

// Runs SQL on `uri` with psql (for tests that tamper with the tables); throws if it fails.
inline void psql(const std::string& uri, const std::string& sql) {
  std::string quoted;
  for (char c : sql) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  const std::string line =
      "psql -q -X -v ON_ERROR_STOP=1 '" + uri + "' -c '" + quoted + "' >/dev/null 2>&1";
  if (std::system(line.c_str()) != 0) throw std::runtime_error("failed: psql " + sql);
}

}  // namespace vfreg::testing
