#pragma once
// Connections to one database, shared by the server's threads. A lost connection is dropped and
// replaced on the next call; while the database is away, connecting is retried with exponential
// backoff (0.1 s doubling to 5 s) and calls in between fail at once with StoreError(unavailable),
// so no call hangs on a dead database.

#include <chrono>
#include <functional>
#include <mutex>
#include <vector>

#include "connection.hpp"

namespace vfreg::service::pg {

class Pool {
 public:
  explicit Pool(std::string uri) : uri_(std::move(uri)) {}

  // Runs `work` on a connection. In a transaction when `transaction`: BEGIN, work, COMMIT, and a
  // ROLLBACK on any failure, so that nothing half-done is ever visible. A connection found dead at
  // BEGIN (the database restarted since it was last used) is replaced once, transparently: nothing
  // was sent yet. Connection loss otherwise becomes StoreError(unavailable); other errors pass.
  void run(const std::function<void(Connection&)>& work, bool transaction);

  // After the listener got through: the database is back, connect at once on the next call.
  void reset_backoff();
  const std::string& uri() const { return uri_; }

 private:
  std::unique_ptr<Connection> take();
  void give_back(std::unique_ptr<Connection> c);
  [[noreturn]] void lost(const Error& e);

  std::string uri_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Connection>> idle_;
  std::chrono::steady_clock::time_point next_try_{};
  std::chrono::milliseconds delay_{0};
  std::string last_error_;
};

}  // namespace vfreg::service::pg
