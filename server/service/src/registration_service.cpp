#include "registration_service.hpp"

#include "requests.hpp"
#include "streamed_job.hpp"
#include "vfreg/registration/by_mode.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::service {

grpc::Status RegistrationService::Register(grpc::ServerContext* context,
                                           const v1::RegisterRequest* request,
                                           grpc::ServerWriter<v1::RegisterEvent>* writer) {
  Call call(context, "Register", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  struct State {
    RegisterInput in;
    registration::RegistrationResult result;
  };
  auto state = std::make_shared<State>();
  try {  // everything checked before the job is queued
    state->in = read_request(*request, limits_);
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  double queued = 0.0;
  auto work = [state](Job& job) {
    registration::ModeOptions o = state->in.options;
    o.progress = [&job](const registration::IterationInfo& i) {
      job.report(i);
      return !job.cancelled();
    };
    state->result = registration::register_by_mode(state->in.fixed, state->in.moving, o);
  };
  const grpc::Status status =
      run_streamed(scheduler_, context, writer, call, work,
                   {.plain = registration::to_string(state->in.options.mode),
                    .field_beta_mm = state->in.options.beta_mm},
                   &queued);
  if (!status.ok()) return call.finish(status);
  v1::RegisterEvent event;
  auto* r = event.mutable_result();
  wire::to_proto(state->result.moved, r->mutable_moved());
  wire::to_proto(state->result.transform, r->mutable_transform());
  if (request->return_correspondences())
    wire::to_proto(state->result.correspondences, r->mutable_correspondences());
  state->result.stats.seconds_queued = queued;
  wire::to_proto(state->result.stats, r->mutable_stats());
  wire::to_proto(state->result.fit_check, r->mutable_fit_check());
  call.sent(event.ByteSizeLong());
  if (!writer->Write(event)) return call.finish({grpc::StatusCode::CANCELLED, "client gone"});
  return call.finish(grpc::Status::OK);
}

grpc::Status RegistrationService::Apply(grpc::ServerContext* context,
                                        const v1::ApplyRequest* request,
                                        v1::ApplyResponse* response) {
  Call call(context, "Apply", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  try {
    const registration::Transform t = wire::from_proto(request->transform(), "transform");
    const geometry::PointSet p = wire::from_proto(request->points(), "points", limits_);
    geometry::Points moved;
    scheduler_.run_in_arena([&] { moved = t.apply(p.points); });
    wire::to_proto(moved, response->mutable_points());
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  call.sent(response->ByteSizeLong());
  return call.finish(grpc::Status::OK);
}

}  // namespace vfreg::service
