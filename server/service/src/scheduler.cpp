#include "vfreg/service/scheduler.hpp"

#include <algorithm>

namespace vfreg::service {

Job::Job(Work work) : work_(std::move(work)), submitted_(std::chrono::steady_clock::now()) {}

void Job::report(const registration::IterationInfo& info) {
  {
    std::lock_guard lock(mutex_);
    progress_.push_back(info);
  }
  changed_.notify_all();
}

bool Job::commit() {
  std::lock_guard lock(mutex_);  // against a cancel() in between
  if (cancelled()) return false;
  committed_ = true;
  return true;
}

void Job::cancel() {
  {
    std::lock_guard lock(mutex_);
    if (committed_) return;
    cancel_.store(true);
  }
  changed_.notify_all();
}

bool Job::wait(std::vector<registration::IterationInfo>& out, std::chrono::milliseconds timeout) {
  out.clear();
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return done_ || !progress_.empty(); });
  out.swap(progress_);
  return done_;
}

std::exception_ptr Job::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

std::string Job::withdrawn() const {
  std::lock_guard lock(mutex_);
  return withdrawn_;
}

bool Job::started() const {
  std::lock_guard lock(mutex_);
  return started_;
}

bool Job::committed() const {
  std::lock_guard lock(mutex_);
  return committed_;
}

double Job::seconds_queued() const {
  std::lock_guard lock(mutex_);
  const auto end = started_ ? start_ : std::chrono::steady_clock::now();
  return std::chrono::duration<double>(end - submitted_).count();
}

std::exception_ptr Job::run(tbb::task_arena& arena) {
  {
    std::lock_guard lock(mutex_);
    started_ = true;
    start_ = std::chrono::steady_clock::now();
  }
  std::exception_ptr error;
  try {
    arena.execute([&] { work_(*this); });
  } catch (...) {
    error = std::current_exception();
  }
  return error;
}

void Job::finish(std::exception_ptr error) {
  {
    std::lock_guard lock(mutex_);
    done_ = true;
    error_ = error;
    work_ = nullptr;  // release what the work captured, off the owner's thread
  }
  changed_.notify_all();
}

Scheduler::Scheduler(const SchedulerOptions& options)
    : options_(options), arena_(std::make_unique<tbb::task_arena>(std::max(1, options.threads))) {
  for (int i = 0; i < std::max(1, options_.max_jobs); ++i)
    workers_.emplace_back([this] { worker(); });
}

Scheduler::~Scheduler() {
  shutdown();
}

std::shared_ptr<Job> Scheduler::submit(Job::Work work) {
  std::shared_ptr<Job> job(new Job(std::move(work)));
  {
    std::lock_guard lock(mutex_);
    const int free_slots = std::max(0, options_.max_jobs - static_cast<int>(running_.size()));
    const bool room = static_cast<int>(queue_.size()) < options_.queue_length + free_slots;
    if (stopping_ || !room) {
      ++counters_.rejected;
      return nullptr;
    }
    job->sequence_ = ++counters_.accepted;
    queue_.push_back(job);
  }
  wake_.notify_one();
  return job;
}

bool Scheduler::withdraw(const std::shared_ptr<Job>& job, const std::string& why) {
  {
    std::lock_guard lock(mutex_);  // a worker pops under it: the job is queued or taken
    const auto it = std::find(queue_.begin(), queue_.end(), job);
    if (it == queue_.end()) return false;
    queue_.erase(it);
    ++counters_.cancelled;
  }
  {
    std::lock_guard lock(job->mutex_);
    job->withdrawn_ = why;
  }
  job->cancel();
  job->finish(nullptr);
  return true;
}

void Scheduler::run_in_arena(const std::function<void()>& f) {
  arena_->execute(f);
}

void Scheduler::worker() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping
      job = std::move(queue_.front());
      queue_.pop_front();
      if (job->cancelled()) {
        ++counters_.cancelled;
        lock.unlock();
        job->finish(nullptr);
        continue;
      }
      running_.push_back(job);
    }
    const std::exception_ptr error = job->run(*arena_);
    {
      // Counted before the owner hears of the end, so that what it reads next is up to date.
      std::lock_guard lock(mutex_);
      running_.erase(std::find(running_.begin(), running_.end(), job));
      if (job->cancelled()) {
        ++counters_.cancelled;
      } else if (error) {
        ++counters_.failed;
      } else {
        ++counters_.finished;
      }
    }
    job->finish(error);
  }
}

void Scheduler::shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ && workers_.empty()) return;
    stopping_ = true;
    for (auto& j : queue_) j->cancel();
    for (auto& j : running_) j->cancel();
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
  workers_.clear();
}

SchedulerCounters Scheduler::counters() const {
  std::lock_guard lock(mutex_);
  SchedulerCounters c = counters_;
  c.running = static_cast<int>(running_.size());
  c.queued = static_cast<int>(queue_.size());
  return c;
}

}  // namespace vfreg::service
