#include "listener.hpp"

#include <poll.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "connection.hpp"

namespace vfreg::service::pg {

Listener::Listener(std::string uri, std::string channel, std::function<void()> on_news,
                   std::function<void()> on_connected)
    : uri_(std::move(uri)),
      channel_(std::move(channel)),
      on_news_(std::move(on_news)),
      on_connected_(std::move(on_connected)) {
  if (::pipe(wake_) != 0) throw std::runtime_error("listener: pipe() failed");
  thread_ = std::thread([this] { run(); });
}

Listener::~Listener() {
  stopping_.store(true);
  const char b = 1;
  [[maybe_unused]] const auto n = ::write(wake_[1], &b, 1);
  thread_.join();
  ::close(wake_[0]);
  ::close(wake_[1]);
}

bool Listener::pause(int ms) {
  pollfd p{wake_[0], POLLIN, 0};
  ::poll(&p, 1, ms);
  return !stopping_.load();
}

void Listener::run() {
  std::chrono::milliseconds delay{0};
  while (!stopping_.load()) {
    try {
      Connection c(uri_);
      c.exec(("LISTEN " + channel_).c_str());
      if (delay.count() > 0) spdlog::info("model store: the database is back");
      delay = std::chrono::milliseconds{0};
      on_connected_();
      on_news_();  // what was committed while we were away
      connected_.store(true);
      for (;;) {
        pollfd p[2] = {{PQsocket(c.get()), POLLIN, 0}, {wake_[0], POLLIN, 0}};
        ::poll(p, 2, 10'000);
        if (stopping_.load()) return;
        if (PQconsumeInput(c.get()) == 0 || !c.ok())
          throw Error(PQerrorMessage(c.get()), true);
        bool news = false;
        while (PGnotify* n = PQnotifies(c.get())) {
          news = true;
          PQfreemem(n);
        }
        if (news) on_news_();
      }
    } catch (const Error& e) {
      if (connected_.load()) {
        spdlog::warn("model store: lost the database ({}); reconnecting", e.what());
        on_news_();  // watchers look again, and find the database away
        connected_.store(false);
      }
      delay = next_backoff(delay);
      if (!pause(static_cast<int>(delay.count()))) return;
    }
  }
}

}  // namespace vfreg::service::pg
