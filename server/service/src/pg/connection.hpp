#pragma once
// libpq, thinly: one connection, statements with text or binary parameters, their results. Every
// failure is a pg::Error that says whether the connection itself was lost (retry elsewhere, later)
// or the statement failed (with its SQLSTATE).

#include <libpq-fe.h>

#include <algorithm>
#include <chrono>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace vfreg::service::pg {

class Error : public std::runtime_error {
 public:
  Error(const std::string& what, bool connection_lost, std::string sqlstate = {})
      : std::runtime_error(what), lost_(connection_lost), sqlstate_(std::move(sqlstate)) {}
  bool connection_lost() const { return lost_; }
  const std::string& sqlstate() const { return sqlstate_; }  // "23505": a unique violation

 private:
  bool lost_;
  std::string sqlstate_;
};

struct Param {
  std::string_view data;
  bool binary = false;  // bytea as raw bytes
};

class Result {
 public:
  explicit Result(PGresult* r) : r_(r, &PQclear) {}
  int rows() const { return PQntuples(r_.get()); }
  // A cell's bytes: text for text-format results, raw for binary ones (cast non-bytea to ::text).
  std::string_view at(int row, int column) const {
    return {PQgetvalue(r_.get(), row, column),
            static_cast<std::size_t>(PQgetlength(r_.get(), row, column))};
  }
  long affected() const;  // rows an INSERT / UPDATE / DELETE touched

 private:
  std::unique_ptr<PGresult, decltype(&PQclear)> r_;
};

class Connection {
 public:
  // `uri`: a libpq connection string or URI. Throws Error(connection_lost) if it cannot connect.
  explicit Connection(const std::string& uri);
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  // One statement (parameters $1, $2, ...); binary_result: every column comes back in binary.
  Result exec(const char* sql, std::initializer_list<Param> params = {}, bool binary_result = false);
  // Several statements, no parameters (a migration).
  void script(const char* sql);
  bool ok() const { return PQstatus(c_.get()) == CONNECTION_OK; }
  PGconn* get() const { return c_.get(); }

 private:
  Result checked(PGresult* raw);  // the result, or the Error it holds
  std::unique_ptr<PGconn, decltype(&PQfinish)> c_;
};

// The pause before the next attempt to reach a database that was not there: 0.1 s, doubling to 5 s
// (the pool's and the listener's alike).
inline std::chrono::milliseconds next_backoff(std::chrono::milliseconds last) {
  return std::clamp(last * 2, std::chrono::milliseconds{100}, std::chrono::milliseconds{5000});
}

// The URI with its password (if any) blanked, for logs and messages.
std::string redacted(const std::string& uri);

}  // namespace vfreg::service::pg
