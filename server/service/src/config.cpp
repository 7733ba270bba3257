#include "vfreg/service/config.hpp"

#include <toml++/toml.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "vfreg/service/postgres_store.hpp"

namespace vfreg::service {
namespace {

template <class T>
void take(const toml::table& t, const char* key, T& out) {
  const toml::node* n = t.get(key);
  if (!n) return;
  if constexpr (std::is_same_v<T, bool>) {
    if (!n->is_boolean())
      throw ConfigError(std::string("config: '") + key + "' must be true/false");
    out = n->as_boolean()->get();
  } else if constexpr (std::is_integral_v<T>) {
    if (!n->is_integer())
      throw ConfigError(std::string("config: '") + key + "' must be an integer");
    out = static_cast<T>(n->as_integer()->get());
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!n->is_number()) throw ConfigError(std::string("config: '") + key + "' must be a number");
    out = n->value<T>().value();
  } else {
    if (!n->is_string()) throw ConfigError(std::string("config: '") + key + "' must be a string");
    out = n->as_string()->get();
  }
}

std::string host_of(const std::string& host_port) {
  if (!host_port.empty() && host_port.front() == '[') {
    const auto close = host_port.find(']');
    return close == std::string::npos ? host_port : host_port.substr(1, close - 1);
  }
  const auto colon = host_port.rfind(':');
  return colon == std::string::npos ? host_port : host_port.substr(0, colon);
}

void require_file(const std::string& path, const char* option) {
  if (!path.empty() && !std::filesystem::is_regular_file(path))
    throw ConfigError(std::string(option) + ": " + path + ": no such file");
}

}  // namespace

void load_toml(const std::string& path, ServerConfig& c) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw ConfigError("--config: " + path + ": " + std::string(e.description()) + " at line " +
                      std::to_string(e.source().begin.line));
  }
  static const char* known[] = {"listen",       "data_dir",       "threads",    "max_jobs",
                                "queue_length", "max_message_mb", "log_level",  "tls_cert",
                                "tls_key",      "client_ca",      "token_file", "insecure",
                                "port_file",    "wide_field_mm", "store",      "rt_cpu"};
  for (const auto& [key, value] : t) {
    bool ok = false;
    for (const char* k : known) ok = ok || key.str() == k;
    if (!ok)
      throw ConfigError("--config: " + path + ": unknown key '" + std::string(key.str()) + "'");
  }
  take(t, "listen", c.listen);
  take(t, "data_dir", c.data_dir);
  take(t, "threads", c.threads);
  take(t, "max_jobs", c.max_jobs);
  take(t, "queue_length", c.queue_length);
  take(t, "max_message_mb", c.max_message_mb);
  take(t, "log_level", c.log_level);
  take(t, "tls_cert", c.tls_cert);
  take(t, "tls_key", c.tls_key);
  take(t, "client_ca", c.client_ca);
  take(t, "token_file", c.token_file);
  take(t, "insecure", c.insecure);
  take(t, "port_file", c.port_file);
  take(t, "wide_field_mm", c.wide_field_mm);
  take(t, "store", c.store);
  take(t, "rt_cpu", c.rt_cpu);
}

bool is_loopback(const std::string& host_port) {
  const std::string h = host_of(host_port);
  return h == "localhost" || h == "::1" || h.rfind("127.", 0) == 0;
}

void finalize(ServerConfig& c) {
  if (c.listen.find(':') == std::string::npos)
    throw ConfigError("--listen: '" + c.listen + "' is not HOST:PORT");
  if (c.threads < 0) throw ConfigError("--threads: must be >= 0");
  if (c.threads == 0)
    c.threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) - 1);
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  if (c.rt_cpu < -1 || c.rt_cpu >= cores)
    throw ConfigError("--rt-cpu: " + std::to_string(c.rt_cpu) + " is not -1 or a core 0-" +
                      std::to_string(cores - 1));
  if (c.rt_cpu >= 0 && cores < 2) throw ConfigError("--rt-cpu: one core only, none to leave free");
  if (c.max_jobs < 1) throw ConfigError("--max-jobs: must be >= 1");
  if (c.queue_length < 0) throw ConfigError("--queue-length: must be >= 0");
  if (!(c.wide_field_mm >= 0.0) || !std::isfinite(c.wide_field_mm))
    throw ConfigError("--wide-field-mm: must be >= 0 (0: one run)");
  if (c.max_message_mb < 1 || c.max_message_mb > 2047)
    throw ConfigError("--max-message-mb: must be in [1, 2047]");
  static const char* levels[] = {"trace", "debug", "info", "warn", "error", "critical", "off"};
  bool level_ok = false;
  for (const char* l : levels) level_ok = level_ok || c.log_level == l;
  if (!level_ok) throw ConfigError("--log-level: '" + c.log_level + "' is not a level");
  if (c.tls_cert.empty() != c.tls_key.empty())
    throw ConfigError("--tls-cert and --tls-key go together");
  if (!c.client_ca.empty() && c.tls_cert.empty())
    throw ConfigError("--client-ca needs --tls-cert and --tls-key");
  require_file(c.tls_cert, "--tls-cert");
  require_file(c.tls_key, "--tls-key");
  require_file(c.client_ca, "--client-ca");
  if (!c.token_file.empty()) read_token(c.token_file);
  if (!is_loopback(c.listen) && c.tls_cert.empty() && !c.insecure)
    throw ConfigError("--listen " + c.listen +
                      ": not a loopback address; configure --tls-cert/--tls-key, or pass "
                      "--insecure to serve it in plain text");
  if (!c.store.empty()) {
    if (!is_postgres_uri(c.store))
      throw ConfigError("--store: '" + c.store.substr(0, 40) +
                        "' is not a postgresql://… URI (leave it out for the data dir)");
    if (!c.data_dir.empty()) throw ConfigError("--store and --data-dir: give one, not both");
    return;
  }
  if (c.data_dir.empty()) {
    const char* home = std::getenv("HOME");
    if (!home || !*home) throw ConfigError("--data-dir: not given and HOME is not set");
    c.data_dir = std::string(home) + "/.local/share/vfreg";
  }
}

std::string read_token(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError("--token-file: " + path + ": cannot read");
  std::string line;
  std::getline(in, line);
  const auto b = line.find_first_not_of(" \t\r\n");
  const auto e = line.find_last_not_of(" \t\r\n");
  if (b == std::string::npos) throw ConfigError("--token-file: " + path + ": empty");
  return line.substr(b, e - b + 1);
}

}  // namespace vfreg::service
