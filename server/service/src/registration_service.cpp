#include "registration_service.hpp"

#include "streamed_job.hpp"
#include "vfreg/registration/by_mode.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::service {

registration::ModeOptions mode_options(const v1::RegisterRequest& r) {
  registration::ModeOptions o;
  switch (r.mode()) {
    case v1::MODE_NONRIGID:
      o.mode = registration::Mode::nonrigid;
      break;
    case v1::MODE_RIGID:
      o.mode = registration::Mode::rigid;
      break;
    case v1::MODE_AFFINE:
      o.mode = registration::Mode::affine;
      break;
    default:
      throw wire::WireError("mode: unknown value " + std::to_string(r.mode()));
  }
  const auto& p = r.options();
  if (p.has_w()) o.w = p.w();
  if (p.max_iterations() != 0) o.max_iterations = p.max_iterations();
  if (p.has_tolerance()) o.tolerance = p.tolerance();
  if (p.beta_mm() != 0.0) o.beta_mm = p.beta_mm();
  if (p.lambda() != 0.0) o.lambda = p.lambda();
  o.rank = p.rank();
  switch (p.solver()) {
    case v1::SOLVER_AUTO:
      o.solver = registration::NonrigidSolver::automatic;
      break;
    case v1::SOLVER_DENSE:
      o.solver = registration::NonrigidSolver::dense;
      break;
    case v1::SOLVER_LOWRANK:
      o.solver = registration::NonrigidSolver::lowrank;
      break;
    case v1::SOLVER_SPARSE:
      o.solver = registration::NonrigidSolver::sparse;
      break;
    default:
      throw wire::WireError("options.solver: unknown value " + std::to_string(p.solver()));
  }
  try {
    registration::check(o);
  } catch (const registration::RegistrationError& e) {
    throw wire::WireError(std::string("options.") + e.what());
  }
  return o;
}

grpc::Status RegistrationService::Register(grpc::ServerContext* context,
                                           const v1::RegisterRequest* request,
                                           grpc::ServerWriter<v1::RegisterEvent>* writer) {
  Call call(context, "Register", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  struct State {
    geometry::PointSet X, Y;
    registration::ModeOptions options;
    registration::RegistrationResult result;
  };
  auto state = std::make_shared<State>();
  try {  // everything checked before the job is queued
    state->X = wire::from_proto(request->fixed(), "fixed", limits_);
    state->Y = wire::from_proto(request->moving(), "moving", limits_);
    if (state->X.size() == 0) throw wire::WireError("fixed: no points");
    if (state->Y.size() == 0) throw wire::WireError("moving: no points");
    state->options = mode_options(*request);
    if (state->options.rank > state->Y.size())
      throw wire::WireError("options.rank: " + std::to_string(state->options.rank) +
                            " is larger than the " + std::to_string(state->Y.size()) +
                            " moving points");
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  double queued = 0.0;
  auto work = [state](Job& job) {
    registration::ModeOptions o = state->options;
    o.progress = [&job](const registration::IterationInfo& i) {
      job.report(i);
      return !job.cancelled();
    };
    state->result = registration::register_by_mode(state->X, state->Y, o);
  };
  const grpc::Status status = run_streamed(scheduler_, context, writer, call, work, &queued);
  if (!status.ok()) return call.finish(status);
  v1::RegisterEvent event;
  auto* r = event.mutable_result();
  wire::to_proto(state->result.moved, r->mutable_moved());
  wire::to_proto(state->result.transform, r->mutable_transform());
  if (request->return_correspondences())
    wire::to_proto(state->result.correspondences, r->mutable_correspondences());
  wire::to_proto(state->result.stats, r->mutable_stats());
  r->mutable_stats()->set_seconds_queued(queued);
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
