#include "vfreg/client/client.hpp"

#include "fixture_decode.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/v1/registration.grpc.pb.h"
#include "vfreg/wire/convert.hpp"

namespace vfreg::client {
namespace {

namespace v1 = ::vfreg::v1;

v1::Solver solver_of(api::NonrigidSolver s) {
  switch (s) {
    case api::NonrigidSolver::dense:
      return v1::SOLVER_DENSE;
    case api::NonrigidSolver::lowrank:
      return v1::SOLVER_LOWRANK;
    case api::NonrigidSolver::sparse:
      return v1::SOLVER_SPARSE;
    case api::NonrigidSolver::automatic:
      break;
  }
  return v1::SOLVER_AUTO;
}

FixtureVersion decode(const v1::FixtureVersion& m) {
  FixtureVersion v;
  static_cast<FixtureData&>(v) = decode_fixture_data(m);
  v.points = wire::from_proto(m.points(), "version.points");
  v.correspondences = wire::from_proto(m.correspondences(), "version.correspondences");
  v.stats = wire::from_proto(m.stats());
  v.vertex_confidence_mm = wire::errors_from_proto(m.vertex_confidence_mm(), v.mesh.vertex_count(),
                                                   "version.vertex_confidence_mm");
  return v;
}

}  // namespace

struct Client::Impl {
  explicit Impl(ClientOptions o) : channel(std::move(o)) {}
  Channel channel;
  std::unique_ptr<v1::Registration::Stub> registration = v1::Registration::NewStub(channel.get());
  std::unique_ptr<v1::Fixtures::Stub> fixtures = v1::Fixtures::NewStub(channel.get());
  std::unique_ptr<grpc::health::v1::Health::Stub> health =
      grpc::health::v1::Health::NewStub(channel.get());
  template <class Call>
  void unary(const char* name, bool idempotent, Call&& call) const {
    channel.unary(name, idempotent, std::forward<Call>(call));
  }
  template <class Event, class Start, class OnEvent>
  void job(const char* name, bool idempotent, Start&& start, OnEvent&& on_event) const {
    channel.job<Event>(name, idempotent, std::forward<Start>(start),
                       std::forward<OnEvent>(on_event));
  }
};

Client::Client(ClientOptions options) : impl_(std::make_unique<Impl>(std::move(options))) {}

Client::~Client() = default;

bool Client::health(const std::string& service) {
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse res;
  impl_->unary("Health.Check", true,
               [&](grpc::ClientContext& c) { return impl_->health->Check(&c, req, &res); });
  return res.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

Registered Client::register_points(const geometry::PointSet& fixed,
                                   const geometry::PointSet& moving,
                                   const api::RegistrationOptions& o, bool correspondences) {
  v1::RegisterRequest req;
  wire::to_proto(fixed, req.mutable_fixed());
  wire::to_proto(moving, req.mutable_moving());
  req.set_mode(o.mode == api::Mode::rigid    ? v1::MODE_RIGID
               : o.mode == api::Mode::affine ? v1::MODE_AFFINE
                                             : v1::MODE_NONRIGID);
  auto* p = req.mutable_options();
  p->set_w(o.w);
  p->set_max_iterations(o.max_iterations);
  p->set_tolerance(o.tolerance);
  p->set_beta_mm(o.beta_mm);
  p->set_lambda(o.lambda);
  p->set_solver(solver_of(o.solver));
  p->set_rank(o.rank);
  req.set_return_correspondences(correspondences);
  Registered r;
  bool got = false;
  impl_->job<v1::RegisterEvent>(
      "Register", true,
      [&](grpc::ClientContext& c) { return impl_->registration->Register(&c, req); },
      [&](const v1::RegisterEvent& e) {
        if (e.has_progress()) return !o.progress || o.progress(wire::from_proto(e.progress()));
        r.moved = wire::from_proto(e.result().moved(), "result.moved").points;
        r.transform = e.result().transform();
        r.correspondences =
            wire::from_proto(e.result().correspondences(), "result.correspondences");
        r.stats = wire::from_proto(e.result().stats());
        r.fit_check = wire::from_proto(e.result().fit_check(), "result.fit_check");
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "Register: the server sent no result");
  return r;
}

geometry::Points Client::apply(const v1::Transform& t, const geometry::Points& points) {
  v1::ApplyRequest req;
  *req.mutable_transform() = t;
  wire::to_proto(points, req.mutable_points());
  v1::ApplyResponse res;
  impl_->unary("Apply", true,
               [&](grpc::ClientContext& c) { return impl_->registration->Apply(&c, req, &res); });
  return wire::from_proto(res.points(), "points").points;
}

ModelCreated Client::create_model(const std::string& name, const geometry::TriangleMesh& mesh,
                                  const geometry::Points& curve, const geometry::PointSet* laser,
                                  const api::ModelOptions& o,
                                  const api::ProgressCallback& progress) {
  v1::CreateModelRequest req;
  req.set_name(name);
  wire::to_proto(mesh, req.mutable_mesh());
  wire::to_proto(curve, req.mutable_curve_digitized());
  if (laser) wire::to_proto(*laser, req.mutable_laser_scan());
  auto* p = req.mutable_options();
  p->set_degree(o.degree);
  p->set_curve_spacing_mm(o.curve_spacing_mm);
  p->set_sample_spacing_mm(o.sample_spacing_mm);
  p->set_max_curve_distance_mm(o.max_curve_distance_mm);
  p->set_laser_mode(o.laser == api::LaserRegistration::rigid    ? v1::LASER_RIGID
                    : o.laser == api::LaserRegistration::affine ? v1::LASER_AFFINE
                                                                : v1::LASER_NONRIGID);
  ModelCreated out;
  bool got = false;
  impl_->job<v1::ModelEvent>(
      "CreateModel", false,
      [&](grpc::ClientContext& c) { return impl_->fixtures->CreateModel(&c, req); },
      [&](const v1::ModelEvent& e) {
        if (e.has_progress()) return !progress || progress(wire::from_proto(e.progress()));
        out.info = wire::from_proto(e.created().info());
        if (e.created().has_laser_stats())
          out.laser_stats = wire::from_proto(e.created().laser_stats());
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "CreateModel: no result");
  return out;
}

api::ModelInfo Client::model_info(const std::string& name) {
  v1::GetModelRequest req;
  req.set_name(name);
  req.set_info_only(true);
  v1::Model res;
  impl_->unary("GetModel", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->GetModel(&c, req, &res); });
  return wire::from_proto(res.info());
}

Model Client::model(const std::string& name) {
  v1::GetModelRequest req;
  req.set_name(name);
  v1::Model res;
  impl_->unary("GetModel", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->GetModel(&c, req, &res); });
  Model m;
  m.info = wire::from_proto(res.info());
  m.mesh = wire::from_proto(res.mesh(), "mesh");
  m.points = wire::from_proto(res.points(), "points");
  m.curve = wire::from_proto(res.curve(), "curve");
  m.curve_digitized = wire::from_proto(res.curve_digitized(), "curve_digitized");
  return m;
}

std::vector<api::ModelInfo> Client::list_models() {
  v1::ListModelsRequest req;
  v1::ListModelsResponse res;
  impl_->unary("ListModels", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->ListModels(&c, req, &res); });
  std::vector<api::ModelInfo> out;
  for (const auto& m : res.models()) out.push_back(wire::from_proto(m));
  return out;
}

void Client::delete_model(const std::string& name) {
  v1::DeleteModelRequest req;
  req.set_name(name);
  v1::DeleteModelResponse res;
  impl_->unary("DeleteModel", false,
               [&](grpc::ClientContext& c) { return impl_->fixtures->DeleteModel(&c, req, &res); });
}

FixtureVersion Client::update_fixture(const std::string& name, const geometry::PointSet& scan,
                                      const api::ProgressCallback& progress,
                                      const UpdateFixtureOptions& options) {
  v1::UpdateFixtureRequest req;
  req.set_name(name);
  req.set_provisional(options.provisional);
  wire::to_proto(scan, req.mutable_scan());
  FixtureVersion out;
  bool got = false;
  impl_->job<v1::FixtureEvent>(
      "UpdateFixture", false,
      [&](grpc::ClientContext& c) { return impl_->fixtures->UpdateFixture(&c, req); },
      [&](const v1::FixtureEvent& e) {
        if (e.has_progress()) return !progress || progress(wire::from_proto(e.progress()));
        out = decode(e.version());
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "UpdateFixture: no result");
  return out;
}

FixtureVersion Client::get_fixture(const std::string& name, int version) {
  v1::GetFixtureRequest req;
  req.set_name(name);
  req.set_version(version);
  v1::FixtureVersion res;
  impl_->unary("GetFixture", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->GetFixture(&c, req, &res); });
  return decode(res);
}

int Client::watch_fixture(const std::string& name, int after_version,
                          const std::function<bool(const FixtureVersion&)>& on_version,
                          const WatchOptions& w) {
  return watch_versions(
      impl_->channel, name, after_version,
      [&](const v1::FixtureVersion& m) { return on_version(decode(m)); }, w);
}

}  // namespace vfreg::client
