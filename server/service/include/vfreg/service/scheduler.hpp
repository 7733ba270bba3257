#pragma once
// Registrations run here, off the gRPC threads: at most `max_jobs` at once in one TBB arena of
// `threads` (so a registration leaves the robot its core), `queue_length` more waiting, and any
// further submission refused at once. A job's owner can cancel it until the work commits: a queued
// job never starts, a running one sees cancelled() and stops at its next progress check; a
// committed one (it has begun to store what others will see) runs to its end.

#include <tbb/task_arena.h>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "vfreg/registration/options.hpp"

namespace vfreg::service {

class Job {
 public:
  using Work = std::function<void(Job&)>;

  // --- for the work
  bool cancelled() const { return cancel_.load(std::memory_order_relaxed); }
  void report(const registration::IterationInfo& info);
  // The point of no return, just before the work stores its result: false (and nothing may be
  // stored) when the job was cancelled first; after true, cancel() no longer stops the job.
  bool commit();

  // --- for the owner
  void cancel();
  // Waits up to `timeout` for progress or the end; moves pending progress into `out` (cleared
  // first). True once the job has finished (or will never run).
  bool wait(std::vector<registration::IterationInfo>& out, std::chrono::milliseconds timeout);
  std::exception_ptr error() const;  // what the work threw, if anything
  // Why the scheduler withdrew the job before it started (Scheduler::withdraw); empty otherwise.
  std::string withdrawn() const;
  bool started() const;
  bool committed() const;
  long long sequence() const { return sequence_; }  // 1, 2, ... in the order accepted
  double seconds_queued() const;

 private:
  friend class Scheduler;
  explicit Job(Work work);
  std::exception_ptr run(tbb::task_arena& arena);  // the work's exception, if any
  void finish(std::exception_ptr error);

  Work work_;
  std::atomic<bool> cancel_{false};
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<registration::IterationInfo> progress_;
  bool started_ = false, committed_ = false, done_ = false;
  std::exception_ptr error_;
  std::string withdrawn_;
  long long sequence_ = 0;  // set by submit before the job is shared
  std::chrono::steady_clock::time_point submitted_, start_;
};

struct SchedulerOptions {
  int threads = 1;
  int max_jobs = 1;
  int queue_length = 8;
};

struct SchedulerCounters {
  long long accepted = 0, rejected = 0, finished = 0, cancelled = 0, failed = 0;
  int running = 0, queued = 0;
};

class Scheduler {
 public:
  explicit Scheduler(const SchedulerOptions& options);
  ~Scheduler();  // cancels everything and joins
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  // nullptr when the queue is full (or the scheduler is shutting down).
  std::shared_ptr<Job> submit(Job::Work work);
  // Takes a job that has not started out of the queue: it never runs, ends now (cancelled,
  // Job::withdrawn() = `why`). False where it is running, done, or not queued here.
  bool withdraw(const std::shared_ptr<Job>& job, const std::string& why);
  // Runs f in the registration arena on the calling thread (short calls such as Apply).
  void run_in_arena(const std::function<void()>& f);
  // Stops accepting; cancels queued and running jobs; joins the workers.
  void shutdown();
  SchedulerCounters counters() const;

 private:
  void worker();

  SchedulerOptions options_;
  std::unique_ptr<tbb::task_arena> arena_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::shared_ptr<Job>> queue_;
  std::vector<std::shared_ptr<Job>> running_;
  std::vector<std::thread> workers_;
  bool stopping_ = false;
  SchedulerCounters counters_;
};

}  // namespace vfreg::service
