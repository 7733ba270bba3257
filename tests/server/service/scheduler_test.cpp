// The job scheduler: bounded queue, cancellation before and during a run, errors, the arena.

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <thread>

#include "vfreg/service/scheduler.hpp"

namespace vfreg::service {
namespace {

using namespace std::chrono_literals;

// A job that reports once, then spins until cancelled or released.
Job::Work blocking(std::atomic<bool>& release, std::atomic<int>& ran) {
  return [&](Job& job) {
    ++ran;
    job.report({1, 1.0, 0.0, 0.0});
    while (!job.cancelled() && !release.load()) std::this_thread::sleep_for(1ms);
  };
}

bool drain(Job& job, std::chrono::milliseconds limit = 5s) {
  std::vector<registration::IterationInfo> batch;
  const auto end = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < end)
    if (job.wait(batch, 10ms)) return true;
  return false;
}

TEST(Scheduler, AcceptsMaxJobsPlusQueueThenRefuses) {
  Scheduler s({1, 1, 2});
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  std::vector<std::shared_ptr<Job>> jobs;
  for (int i = 0; i < 3; ++i) jobs.push_back(s.submit(blocking(release, ran)));
  for (const auto& j : jobs) ASSERT_NE(j, nullptr);
  EXPECT_EQ(s.submit(blocking(release, ran)), nullptr);  // 1 running + 2 waiting: full
  EXPECT_EQ(s.counters().rejected, 1);
  release = true;
  for (const auto& j : jobs) EXPECT_TRUE(drain(*j));
  EXPECT_EQ(ran.load(), 3);
  EXPECT_EQ(s.counters().finished, 3);
  EXPECT_NE(s.submit(blocking(release, ran)), nullptr);  // room again
}

TEST(Scheduler, ProgressReachesTheOwnerAndCancelStopsARunningJob) {
  Scheduler s({1, 1, 0});
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  auto job = s.submit(blocking(release, ran));
  ASSERT_NE(job, nullptr);
  std::vector<registration::IterationInfo> batch;
  while (batch.empty()) job->wait(batch, 10ms);
  EXPECT_EQ(batch[0].iteration, 1);
  EXPECT_TRUE(job->started());
  job->cancel();
  EXPECT_TRUE(drain(*job));
  EXPECT_EQ(s.counters().cancelled, 1);
  EXPECT_EQ(s.counters().running, 0);
}

TEST(Scheduler, ACommittedJobIgnoresCancelAndAnUncommittedOneCannotCommit) {
  Scheduler s({1, 1, 2});
  std::atomic<bool> committed{false}, release{false};
  auto job = s.submit([&](Job& j) {
    committed = j.commit();
    while (!release.load()) std::this_thread::sleep_for(1ms);
  });
  while (!committed.load()) std::this_thread::sleep_for(1ms);
  job->cancel();  // too late: the work has begun to store
  EXPECT_FALSE(job->cancelled());
  release = true;
  ASSERT_TRUE(drain(*job));
  EXPECT_TRUE(job->committed());

  std::atomic<bool> cancelled{false};
  auto late = s.submit([&](Job& j) {
    while (!j.cancelled()) std::this_thread::sleep_for(1ms);
    cancelled = !j.commit();
  });
  while (!late->started()) std::this_thread::sleep_for(1ms);
  late->cancel();
  ASSERT_TRUE(drain(*late));
  EXPECT_TRUE(cancelled.load());
  EXPECT_FALSE(late->committed());
}

TEST(Scheduler, ACancelledQueuedJobNeverRuns) {
  Scheduler s({1, 1, 4});
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  auto first = s.submit(blocking(release, ran));
  auto second = s.submit(blocking(release, ran));
  second->cancel();
  release = true;
  EXPECT_TRUE(drain(*first));
  EXPECT_TRUE(drain(*second));
  EXPECT_EQ(ran.load(), 1);
  EXPECT_FALSE(second->started());
}

// A newer request superseding a queued one: withdrawn, it ends at once (the running job still
// holds the slot), never runs and says why; a running job cannot be withdrawn.
TEST(Scheduler, AWithdrawnQueuedJobEndsAtOnceNeverRunsAndSaysWhy) {
  Scheduler s({1, 1, 4});
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  auto first = s.submit(blocking(release, ran));
  auto second = s.submit(blocking(release, ran));
  auto third = s.submit(blocking(release, ran));
  EXPECT_LT(first->sequence(), second->sequence());
  EXPECT_LT(second->sequence(), third->sequence());
  while (!first->started()) std::this_thread::sleep_for(1ms);
  EXPECT_FALSE(s.withdraw(first, "running"));
  EXPECT_TRUE(s.withdraw(second, "superseded"));
  EXPECT_FALSE(s.withdraw(second, "twice"));
  EXPECT_TRUE(drain(*second, 1s));  // before the running job is released
  EXPECT_EQ(second->withdrawn(), "superseded");
  EXPECT_TRUE(second->cancelled());
  EXPECT_EQ(first->withdrawn(), "");
  EXPECT_EQ(s.counters().queued, 1);
  release = true;
  EXPECT_TRUE(drain(*first));
  EXPECT_TRUE(drain(*third));
  EXPECT_EQ(ran.load(), 2);
  EXPECT_FALSE(second->started());
  EXPECT_EQ(s.counters().cancelled, 1);
  EXPECT_EQ(s.counters().finished, 2);
}

TEST(Scheduler, WorkErrorsComeBackToTheOwner) {
  Scheduler s({1, 1, 1});
  auto job = s.submit([](Job&) { throw std::runtime_error("boom"); });
  EXPECT_TRUE(drain(*job));
  ASSERT_TRUE(job->error());
  EXPECT_THROW(std::rethrow_exception(job->error()), std::runtime_error);
  EXPECT_EQ(s.counters().failed, 1);
}

TEST(Scheduler, WorkRunsInAnArenaOfTheConfiguredSize) {
  Scheduler s({3, 2, 0});
  std::atomic<int> concurrency{0};
  auto job = s.submit([&](Job&) { concurrency = tbb::this_task_arena::max_concurrency(); });
  EXPECT_TRUE(drain(*job));
  EXPECT_EQ(concurrency.load(), 3);
  int inline_concurrency = 0;
  s.run_in_arena([&] { inline_concurrency = tbb::this_task_arena::max_concurrency(); });
  EXPECT_EQ(inline_concurrency, 3);
}

TEST(Scheduler, ShutdownCancelsEverythingAndRefusesMore) {
  Scheduler s({1, 1, 4});
  std::atomic<bool> release{false};
  std::atomic<int> ran{0};
  auto a = s.submit(blocking(release, ran));
  auto b = s.submit(blocking(release, ran));
  while (!a->started()) std::this_thread::sleep_for(1ms);
  s.shutdown();  // returns: the running job saw cancelled()
  EXPECT_TRUE(drain(*a, 10ms));
  EXPECT_TRUE(drain(*b, 10ms));
  EXPECT_EQ(ran.load(), 1);
  EXPECT_EQ(s.submit(blocking(release, ran)), nullptr);
}

}  // namespace
}  // namespace vfreg::service
