#pragma once
// LISTEN on one channel on a connection of its own, on a thread of its own: `on_news` runs for
// every notification, and once after every (re)connect, when notifications may have been missed
// while away (the catch-up: whoever is told looks at the database again). Reconnects with backoff
// (0.1 s doubling to 5 s) for as long as it runs.

#include <atomic>
#include <functional>
#include <string>
#include <thread>

namespace vfreg::service::pg {

class Listener {
 public:
  Listener(std::string uri, std::string channel, std::function<void()> on_news,
           std::function<void()> on_connected);
  ~Listener();  // stops at once (a pipe wakes the thread) and joins
  Listener(const Listener&) = delete;
  Listener& operator=(const Listener&) = delete;

  // Listening now, and the catch-up news of the last connect has been given.
  bool connected() const { return connected_.load(); }

 private:
  void run();
  bool pause(int ms);  // false once stopping

  std::string uri_, channel_;
  std::function<void()> on_news_, on_connected_;
  int wake_[2] = {-1, -1};
  std::atomic<bool> stopping_{false}, connected_{false};
  std::thread thread_;
};

}  // namespace vfreg::service::pg
