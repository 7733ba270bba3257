// Updates while scanning (issue 29) through the real server in process: a provisional version is
// marked so in the stream, GetFixture (latest and by number), WatchFixture and the store across a
// restart; the next provisional batch warm-starts from it (its first run "rigid, warm", in fewer
// rigid iterations than a cold start on the same scan); the final update runs cold and warm with
// the full options and keeps the better; a provisional request still queued is superseded by a
// newer one.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <thread>
#include <vector>

#include "support/small_phantom.hpp"
#include "test_server.hpp"
#include "vfreg/client/fixture_link.hpp"

namespace vfreg::service {
namespace {

using testing::code_of;
using testing::eventually;
using testing::SlowJob;
using testing::TestServer;
using namespace std::chrono_literals;

const phantom::Phantom& ph() {
  static const phantom::Phantom p = phantom::make_phantom(vfreg::testing::small_phantom_options());
  return p;
}

// The exploration's first `share` of raster lines (and of its outliers): a batch under way.
geometry::PointSet batch(double share) {
  return ph().exploration_share(share);
}

void create(const TestServer& s, const std::string& name) {
  s.client().create_model(name, ph().model, ph().curve_model, nullptr,
                          vfreg::testing::small_model_options());
}

// The runs an update streamed, in order: each one's stage and its number of events.
struct Runs {
  std::vector<std::pair<std::string, int>> runs;
  api::ProgressCallback callback() {
    return [this](const api::IterationInfo& i) {
      if (runs.empty() || static_cast<int>(runs.size()) != i.run) runs.push_back({i.stage, 0});
      ++runs.back().second;
      return true;
    };
  }
};

client::FixtureVersion update(const TestServer& s, const std::string& name,
                              const geometry::PointSet& scan, bool provisional,
                              Runs* runs = nullptr) {
  return s.client().update_fixture(name, scan, runs ? runs->callback() : api::ProgressCallback{},
                                   {.provisional = provisional});
}

TEST(ProvisionalFixture, IsMarkedInTheStreamGetWatchAndTheStoreAcrossARestart) {
  const auto dir = testing::fresh_dir("provisional");
  auto s = std::make_unique<TestServer>([](ServerConfig& c) { c.wide_field_mm = 0.0; }, dir);
  create(*s, "m");
  // The robot's link uploads the first batch; the full client the second.
  client::FixtureLink link(s->options());
  const client::FixtureData first =
      link.update_fixture("m", batch(0.5), {}, nullptr, {.provisional = true});
  EXPECT_EQ(first.version, 1);
  EXPECT_TRUE(first.provisional);
  Runs second_runs;
  const client::FixtureVersion second = update(*s, "m", batch(1.0), true, &second_runs);
  const client::FixtureVersion final_version = update(*s, "m", batch(1.0), false);
  // A watch from the start replays every stored version with its mark (no thread: a failed
  // call above ends the test with its message, not with a watcher left joinable).
  std::vector<std::pair<int, bool>> watched;
  s->client().watch_fixture("m", 0, [&](const client::FixtureVersion& v) {
    watched.emplace_back(v.version, v.provisional);
    return watched.size() < 3;
  });
  EXPECT_EQ(second.version, 2);
  EXPECT_TRUE(second.provisional);
  EXPECT_EQ(second_runs.runs.at(0).first, "rigid, warm");
  EXPECT_FALSE(final_version.provisional);
  EXPECT_EQ(watched, (std::vector<std::pair<int, bool>>{{1, true}, {2, true}, {3, false}}));
  auto c = s->client();
  EXPECT_TRUE(c.get_fixture("m", 1).provisional);
  EXPECT_TRUE(c.get_fixture("m", 2).provisional);
  EXPECT_FALSE(c.get_fixture("m").provisional);
  EXPECT_TRUE(link.get_fixture("m", 2).provisional);
  // A batch after the final version starts cold: a new exploration.
  Runs after_final;
  EXPECT_TRUE(update(*s, "m", batch(0.5), true, &after_final).provisional);
  EXPECT_EQ(after_final.runs.at(0).first, "rigid");

  // The store keeps the mark; the poses were in memory, so the next batch starts cold.
  s.reset();
  s = std::make_unique<TestServer>([](ServerConfig& c) { c.wide_field_mm = 0.0; }, dir);
  auto restarted_client = s->client();
  EXPECT_TRUE(restarted_client.get_fixture("m", 2).provisional);
  EXPECT_FALSE(restarted_client.get_fixture("m", 3).provisional);
  EXPECT_TRUE(restarted_client.get_fixture("m").provisional);  // 4, the batch after the final one
  EXPECT_EQ(restarted_client.get_fixture("m", 2).curve, second.curve);
  Runs restarted;
  EXPECT_EQ(update(*s, "m", batch(1.0), true, &restarted).version, 5);
  EXPECT_EQ(restarted.runs.at(0).first, "rigid");
  s.reset();
  std::filesystem::remove_all(dir);
}

// One registration thread, so that both models' sums run in one order. The final update after the
// batches runs twice, from a cold start and from the last batch's pose (either alone lost on some
// exploration, issue 29), every stage of a full update each time, and keeps the better
// (fixture::warm_is_better); on the whole phantom that lands where the twin model's cold update on
// the same scan does.
TEST(ProvisionalFixture, TheFinalUpdateAfterBatchesRunsColdAndWarmAndKeepsTheBetter) {
  TestServer s([](ServerConfig& c) { c.threads = 1; });
  create(s, "a");
  create(s, "b");
  Runs cold_batch, warm_batch, final_runs, twin_runs;
  update(s, "a", batch(0.5), true, &cold_batch);
  const client::FixtureVersion warm = update(s, "a", batch(1.0), true, &warm_batch);
  const client::FixtureVersion final_a = update(s, "a", batch(1.0), false, &final_runs);
  const client::FixtureVersion twin = update(s, "b", batch(1.0), false, &twin_runs);
  EXPECT_EQ(cold_batch.runs.at(0).first, "rigid");
  ASSERT_EQ(warm_batch.runs.at(0).first, "rigid, warm");
  ASSERT_EQ(twin_runs.runs.at(0).first, "rigid");
  // The final update: the twin's runs, then the same again from the warm start.
  ASSERT_EQ(final_runs.runs.size(), 2 * twin_runs.runs.size());
  const std::size_t n = twin_runs.runs.size();
  for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(final_runs.runs[i], twin_runs.runs[i]);
  EXPECT_EQ(final_runs.runs[n].first, "rigid, warm");
  for (std::size_t i = 1; i < n; ++i) EXPECT_EQ(final_runs.runs[n + i].first, twin_runs.runs[i].first);
  // Warm: the previous batch's pose is near this scan's; cold: from the model's own pose.
  EXPECT_LT(warm_batch.runs[0].second, twin_runs.runs[0].second);
  EXPECT_LT(final_runs.runs[n].second, twin_runs.runs[0].second);
  EXPECT_TRUE(warm.provisional);
  EXPECT_FALSE(final_a.provisional);
  EXPECT_LE(final_a.fit_check.residual_mm, twin.fit_check.residual_mm);  // the better kept
  ASSERT_EQ(final_a.curve.rows(), twin.curve.rows());
  const double rms = std::sqrt((final_a.curve - twin.curve).rowwise().squaredNorm().mean());
  EXPECT_LT(rms, 0.25) << "mm between the final update's curve and the cold twin's";
}

// One job slot held by a long registration: of two provisional updates queued behind it the
// older is answered ABORTED at once; a final update queued between them is not superseded.
TEST(ProvisionalFixture, AQueuedBatchIsSupersededByANewerOneNotByOrOfAFinalUpdate) {
  TestServer s([](ServerConfig& c) {
    c.max_jobs = 1;
    c.queue_length = 4;
    c.wide_field_mm = 0.0;
  });
  create(s, "m");
  SlowJob job;
  std::atomic<bool> stop{false};
  job.options.progress = [&](const registration::IterationInfo&) { return !stop.load(); };
  std::thread busy(
      [&] { code_of([&] { s.client().register_points(job.fixed, job.moving, job.options); }); });
  ASSERT_TRUE(eventually([&] { return s.server->counters().running == 1; }));
  auto queued = [&](int n) { return eventually([&] { return s.server->counters().queued == n; }); };
  grpc::StatusCode older_code = grpc::StatusCode::OK;
  std::string older;
  std::thread first([&] {
    try {
      update(s, "m", batch(0.5), true);
    } catch (const client::ClientError& e) {
      older_code = e.code();
      older = e.what();
    }
  });
  ASSERT_TRUE(queued(1));
  client::FixtureVersion final_version, newer;
  std::thread final_update([&] { final_version = update(s, "m", batch(1.0), false); });
  ASSERT_TRUE(queued(2));
  std::thread second([&] { newer = update(s, "m", batch(1.0), true); });
  first.join();  // answered while the slot is still held
  EXPECT_EQ(older_code, grpc::StatusCode::ABORTED);
  EXPECT_NE(older.find("superseded by a newer provisional update of model 'm'"), std::string::npos)
      << older;
  EXPECT_EQ(s.server->counters().running, 1);
  EXPECT_EQ(s.server->counters().queued, 2);
  stop = true;
  busy.join();
  final_update.join();
  second.join();
  EXPECT_EQ(final_version.version, 1);
  EXPECT_FALSE(final_version.provisional);
  EXPECT_EQ(newer.version, 2);
  EXPECT_TRUE(newer.provisional);
  EXPECT_EQ(s.client().model_info("m").versions, 2);
}

}  // namespace
}  // namespace vfreg::service
