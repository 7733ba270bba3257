#include "pool.hpp"

#include "vfreg/fixture/model_store.hpp"

namespace vfreg::service::pg {
namespace {

using fixture::StoreError;
using Clock = std::chrono::steady_clock;
constexpr std::size_t kMaxIdle = 8;

}  // namespace

void Pool::reset_backoff() {
  std::lock_guard lock(mutex_);
  delay_ = std::chrono::milliseconds{0};
  next_try_ = {};
}

std::unique_ptr<Connection> Pool::take() {
  {
    std::lock_guard lock(mutex_);
    while (!idle_.empty()) {
      auto c = std::move(idle_.back());
      idle_.pop_back();
      if (c->ok()) return c;
    }
    const auto now = Clock::now();
    if (now < next_try_) {
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next_try_ - now);
      throw StoreError(StoreError::Kind::unavailable,
                       "the database is unreachable (next attempt in " +
                           std::to_string(wait.count()) + " ms): " + last_error_);
    }
  }
  try {
    auto c = std::make_unique<Connection>(uri_);
    std::lock_guard lock(mutex_);
    delay_ = std::chrono::milliseconds{0};
    return c;
  } catch (const Error& e) {
    lost(e);
  }
}

void Pool::give_back(std::unique_ptr<Connection> c) {
  std::lock_guard lock(mutex_);
  if (c->ok() && idle_.size() < kMaxIdle) idle_.push_back(std::move(c));
}

void Pool::lost(const Error& e) {
  {
    std::lock_guard lock(mutex_);
    delay_ = next_backoff(delay_);
    next_try_ = Clock::now() + delay_;
    last_error_ = e.what();
    idle_.clear();  // they went the same way
  }
  throw StoreError(StoreError::Kind::unavailable, std::string("the database: ") + e.what());
}

void Pool::run(const std::function<void(Connection&)>& work, bool transaction) {
  for (int attempt = 0;; ++attempt) {
    std::unique_ptr<Connection> c = take();
    bool begun = false;
    auto undo = [&] {  // whatever went wrong: nothing of it stays, the connection goes back
      if (begun) {
        try {
          c->exec("ROLLBACK");
        } catch (const Error&) {
        }
      }
      give_back(std::move(c));
    };
    try {
      if (transaction) {
        c->exec("BEGIN");
        begun = true;
      }
      work(*c);
      if (transaction) c->exec("COMMIT");
      give_back(std::move(c));
      return;
    } catch (const Error& e) {
      // Once, on a connection that died while idle: a read again, or a write not yet begun.
      if (e.connection_lost() && attempt == 0 && (!transaction || !begun)) continue;
      if (e.connection_lost()) lost(e);
      undo();
      throw;
    } catch (...) {
      undo();
      throw;
    }
  }
}

}  // namespace vfreg::service::pg
