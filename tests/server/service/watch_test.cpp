// WatchFixture through the real server in process: a watcher sees a version another client
// makes, and resumes across a server restart on the same address, missing nothing. Its own
// executable (label `concurrency`) so the thread-sanitizer preset runs it; the models are made
// without a laser scan (the curve given in the model frame), one registration fewer, so that
// the instrumented build finishes in time.

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <vector>

#include "support/small_phantom.hpp"
#include "test_server.hpp"

namespace vfreg::service {
namespace {

using testing::eventually;
using testing::TestServer;
using namespace std::chrono_literals;

const phantom::Phantom& ph() {
  static const phantom::Phantom p = phantom::make_phantom(vfreg::testing::small_phantom_options());
  return p;
}

// Every 4th exploration point: updates a quarter the work (the watch is what is tested here).
const geometry::PointSet& scan() {
  static const geometry::PointSet s = [] {
    geometry::PointSet t;
    const auto& e = ph().exploration;
    const Eigen::Index n = e.size() / 4;
    t.points.resize(n, 3);
    t.normals.resize(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) t.points.row(i) = e.points.row(4 * i), t.normals.row(i) = e.normals.row(4 * i);
    return t;
  }();
  return s;
}

TEST(Watch, AWatcherReceivesAVersionAnotherClientMakes) {
  TestServer s;
  s.client().create_model("m", ph().model, ph().curve_model, nullptr, vfreg::testing::small_model_options());
  std::atomic<bool> stop{false};
  std::vector<fixture::FixtureVersion> got;
  std::mutex mutex;
  client::WatchOptions w;
  w.stop = &stop;
  std::thread watcher([&] {
    client::Client c(s.options());
    c.watch_fixture(
        "m", 0,
        [&](const fixture::FixtureVersion& v) {
          std::lock_guard lock(mutex);
          got.push_back(v);
          return true;
        },
        w);
  });
  ASSERT_TRUE(eventually([&] { return s.server->watchers() == 1; }));
  const auto made = s.client().update_fixture("m", scan());
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return !got.empty();
  }));
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(got[0].version, 1);
    EXPECT_EQ(got[0].curve, made.curve);
  }
  stop = true;
  watcher.join();
  // The server notices the client leaving and closes its end.
  EXPECT_TRUE(eventually([&] { return s.server->watchers() == 0; }));
}

TEST(Watch, AWatcherReconnectsAcrossARestartAndResumes) {
  auto dir = testing::fresh_dir("restart");
  auto s = std::make_unique<TestServer>(nullptr, dir);
  const int port = s->server->port();
  s->client().create_model("m", ph().model, ph().curve_model, nullptr,
                           vfreg::testing::small_model_options());
  s->client().update_fixture("m", scan());
  std::atomic<bool> stop{false};
  std::vector<int> versions;
  std::mutex mutex;
  client::WatchOptions w;
  w.stop = &stop;
  w.reconnect_delay_s = 0.1;
  std::thread watcher([&] {
    client::Client c(s->options());
    c.watch_fixture(
        "m", 0,
        [&](const fixture::FixtureVersion& v) {
          std::lock_guard lock(mutex);
          versions.push_back(v.version);
          return true;
        },
        w);
  });
  ASSERT_TRUE(eventually([&] {
    std::lock_guard lock(mutex);
    return versions.size() == 1;
  }));
  s.reset();  // the server goes away; the watcher keeps trying
  std::this_thread::sleep_for(300ms);
  s = std::make_unique<TestServer>(
      [&](ServerConfig& c) { c.listen = "127.0.0.1:" + std::to_string(port); }, dir);
  s->client().update_fixture("m", scan());
  ASSERT_TRUE(eventually(
      [&] {
        std::lock_guard lock(mutex);
        return versions.size() == 2;
      },
      10s));
  stop = true;
  watcher.join();
  EXPECT_EQ(versions, (std::vector<int>{1, 2}));  // each once, in order, none lost
  s.reset();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vfreg::service
