#include "connection.hpp"

#include <vector>

namespace vfreg::service::pg {
namespace {

std::string trimmed(const char* message) {
  std::string s = message ? message : "";
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

long Result::affected() const {
  const char* n = PQcmdTuples(r_.get());
  return n && *n ? std::stol(n) : 0;
}

Connection::Connection(const std::string& uri) : c_(nullptr, &PQfinish) {
  // A dead host must not hold a call for long: a connect timeout, TCP keep-alives that notice a
  // silent peer within ~10 s, and a send timeout. Defaults only: the URI, expanded after them,
  // overrides any of these.
  const char* keys[] = {"connect_timeout", "keepalives",      "keepalives_idle",
                        "keepalives_interval", "keepalives_count", "tcp_user_timeout",
                        "application_name", "dbname",          nullptr};
  const char* values[] = {"3", "1", "5", "2", "3", "10000", "vfreg-server", uri.c_str(), nullptr};
  c_.reset(PQconnectdbParams(keys, values, /*expand_dbname=*/1));
  if (!c_ || PQstatus(c_.get()) != CONNECTION_OK)
    throw Error("cannot connect to " + redacted(uri) + ": " +
                    trimmed(c_ ? PQerrorMessage(c_.get()) : "out of memory"),
                true);
  PQsetNoticeProcessor(c_.get(), [](void*, const char*) {}, nullptr);  // NOTICEs are not errors
}

Result Connection::exec(const char* sql, std::initializer_list<Param> params, bool binary_result) {
  std::vector<const char*> values;
  std::vector<int> lengths, formats;
  std::vector<std::string> texts;  // text parameters must end in NUL for libpq: copies that do
  texts.reserve(params.size());    // no reallocation: `values` points into it
  for (const Param& p : params) {
    values.push_back(p.binary ? p.data.data() : texts.emplace_back(p.data).c_str());
    lengths.push_back(static_cast<int>(p.data.size()));
    formats.push_back(p.binary ? 1 : 0);
  }
  return checked(PQexecParams(c_.get(), sql, static_cast<int>(values.size()), nullptr,
                              values.data(), lengths.data(), formats.data(), binary_result ? 1 : 0));
}

void Connection::script(const char* sql) {
  checked(PQexec(c_.get(), sql));
}

Result Connection::checked(PGresult* raw) {
  Result r(raw);
  const ExecStatusType status = raw ? PQresultStatus(raw) : PGRES_FATAL_ERROR;
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return r;
  const char* field = raw ? PQresultErrorField(raw, PG_DIAG_SQLSTATE) : nullptr;
  const std::string state = field ? field : "";
  // No SQLSTATE: libpq's own failure (the socket closed, a server gone); class 08 (connection
  // exception) and 57P0x (the server shutting down, crashed or restarting): the connection is
  // over, even where libpq has not marked it bad yet.
  const bool lost = PQstatus(c_.get()) != CONNECTION_OK || state.empty() ||
                    state.rfind("08", 0) == 0 || state.rfind("57P0", 0) == 0;
  throw Error(trimmed(raw ? PQresultErrorMessage(raw) : PQerrorMessage(c_.get())), lost, state);
}

std::string redacted(const std::string& uri) {
  // postgresql://user:secret@host/db -> postgresql://user:***@host/db
  const auto scheme = uri.find("://");
  if (scheme == std::string::npos) return uri;
  const auto at = uri.find('@', scheme + 3);
  const auto colon = uri.find(':', scheme + 3);
  if (at == std::string::npos || colon == std::string::npos || colon > at) return uri;
  return uri.substr(0, colon + 1) + "***" + uri.substr(at);
}

}  // namespace vfreg::service::pg
