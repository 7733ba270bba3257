#pragma once
// Runs a job on the scheduler for a server-streaming call: each progress report becomes an event on
// the stream (told apart into runs: ProgressRuns), a client that cancels, passes its deadline or
// stops reading cancels the job unless it has committed (Job::commit: what it stored is the call's
// answer, OK), and the handler returns only when the job is over (so the work may use what the
// handler owns). A job the scheduler withdrew before it started (a newer request superseded it)
// ends ABORTED with the reason it was given.

#include <grpcpp/grpcpp.h>

#include <functional>
#include <memory>
#include <string>

#include "call.hpp"
#include "progress_runs.hpp"
#include "vfreg/service/scheduler.hpp"
#include "vfreg/wire/convert.hpp"

namespace vfreg::service {

template <class Event>
grpc::Status run_streamed(Scheduler& scheduler, grpc::ServerContext* context,
                          grpc::ServerWriter<Event>* writer, Call& call, Job::Work work,
                          RunNames names, double* seconds_queued = nullptr,
                          const std::function<void(const std::shared_ptr<Job>&)>& on_queued = {}) {
  const std::shared_ptr<Job> job = scheduler.submit(std::move(work));
  if (!job) {
    const auto c = scheduler.counters();
    return {grpc::StatusCode::RESOURCE_EXHAUSTED,
            "server busy: " + std::to_string(c.running) + " job(s) running and " +
                std::to_string(c.queued) + " waiting; try again later"};
  }
  if (on_queued) on_queued(job);
  std::vector<registration::IterationInfo> batch;
  ProgressRuns runs(std::move(names));
  bool done = false;
  while (!done) {
    done = job->wait(batch, std::chrono::milliseconds(50));
    for (const auto& info : batch) {
      if (job->cancelled()) break;
      Event e;
      runs.to_proto(info, e.mutable_progress());
      call.sent(e.ByteSizeLong());
      if (!writer->Write(e)) job->cancel();  // the client has gone
    }
    if (context->IsCancelled()) job->cancel();
  }
  if (seconds_queued) *seconds_queued = job->seconds_queued();
  if (job->cancelled()) {
    if (const std::string why = job->withdrawn(); !why.empty())
      return {grpc::StatusCode::ABORTED, why};
    if (context->deadline() <= std::chrono::system_clock::now())
      return {grpc::StatusCode::DEADLINE_EXCEEDED, "deadline exceeded; the job was stopped"};
    if (context->IsCancelled())
      return {grpc::StatusCode::CANCELLED, "cancelled; the job was stopped"};
    return {grpc::StatusCode::UNAVAILABLE, "the server is shutting down; the job was stopped"};
  }
  if (const auto error = job->error()) return status_of(error);
  return grpc::Status::OK;
}

}  // namespace vfreg::service
