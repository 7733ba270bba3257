#include "vfreg/client/client.hpp"

#include <thread>

#include "grpc/health/v1/health.grpc.pb.h"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/v1/registration.grpc.pb.h"
#include "vfreg/wire/convert.hpp"

namespace vfreg::client {
namespace {

namespace v1 = ::vfreg::v1;

v1::Solver solver_of(registration::NonrigidSolver s) {
  switch (s) {
    case registration::NonrigidSolver::dense:
      return v1::SOLVER_DENSE;
    case registration::NonrigidSolver::lowrank:
      return v1::SOLVER_LOWRANK;
    case registration::NonrigidSolver::sparse:
      return v1::SOLVER_SPARSE;
    case registration::NonrigidSolver::automatic:
      break;
  }
  return v1::SOLVER_AUTO;
}

}  // namespace

struct Client::Impl {
  explicit Impl(ClientOptions o) : channel(std::move(o)) {}
  Channel channel;
  std::unique_ptr<v1::Registration::Stub> registration =
      v1::Registration::NewStub(channel.get());
  std::unique_ptr<v1::Fixtures::Stub> fixtures = v1::Fixtures::NewStub(channel.get());
  std::unique_ptr<grpc::health::v1::Health::Stub> health =
      grpc::health::v1::Health::NewStub(channel.get());
  void prepare(grpc::ClientContext& c, double timeout_s) const { channel.prepare(c, timeout_s); }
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

registration::RegistrationResult Client::register_points(const geometry::PointSet& fixed,
                                                         const geometry::PointSet& moving,
                                                         const registration::ModeOptions& o,
                                                         bool correspondences) {
  v1::RegisterRequest req;
  wire::to_proto(fixed, req.mutable_fixed());
  wire::to_proto(moving, req.mutable_moving());
  req.set_mode(o.mode == registration::Mode::rigid    ? v1::MODE_RIGID
               : o.mode == registration::Mode::affine ? v1::MODE_AFFINE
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
  registration::RegistrationResult r;
  bool got = false;
  impl_->job<v1::RegisterEvent>(
      "Register", true,
      [&](grpc::ClientContext& c) { return impl_->registration->Register(&c, req); },
      [&](const v1::RegisterEvent& e) {
        if (e.has_progress()) return !o.progress || o.progress(wire::from_proto(e.progress()));
        r.moved = wire::from_proto(e.result().moved(), "result.moved").points;
        r.transform = wire::from_proto(e.result().transform(), "result.transform");
        r.correspondences =
            wire::from_proto(e.result().correspondences(), "result.correspondences");
        r.stats = wire::from_proto(e.result().stats());
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "Register: the server sent no result");
  return r;
}

geometry::Points Client::apply(const registration::Transform& t, const geometry::Points& points) {
  v1::ApplyRequest req;
  wire::to_proto(t, req.mutable_transform());
  wire::to_proto(points, req.mutable_points());
  v1::ApplyResponse res;
  impl_->unary("Apply", true,
               [&](grpc::ClientContext& c) { return impl_->registration->Apply(&c, req, &res); });
  return wire::from_proto(res.points(), "points").points;
}

ModelCreated Client::create_model(const std::string& name, const geometry::TriangleMesh& mesh,
                                  const geometry::Points& curve, const geometry::PointSet* laser,
                                  const fixture::ModelOptions& o) {
  v1::CreateModelRequest req;
  req.set_name(name);
  wire::to_proto(mesh, req.mutable_mesh());
  wire::to_proto(curve, req.mutable_curve_digitized());
  if (laser) wire::to_proto(*laser, req.mutable_laser_scan());
  auto* p = req.mutable_options();
  p->set_degree(o.degree);
  p->set_curve_spacing_mm(o.curve_spacing_mm);
  p->set_sample_spacing_mm(o.sample_spacing_mm);
  p->set_laser_mode(o.laser == fixture::LaserRegistration::rigid    ? v1::LASER_RIGID
                    : o.laser == fixture::LaserRegistration::affine ? v1::LASER_AFFINE
                                                                    : v1::LASER_NONRIGID);
  ModelCreated out;
  bool got = false;
  impl_->job<v1::ModelEvent>(
      "CreateModel", false,
      [&](grpc::ClientContext& c) { return impl_->fixtures->CreateModel(&c, req); },
      [&](const v1::ModelEvent& e) {
        if (e.has_progress())
          return !o.dreg.progress || o.dreg.progress(wire::from_proto(e.progress()));
        out.info = wire::from_proto(e.created().info());
        if (e.created().has_laser_stats())
          out.laser_stats = wire::from_proto(e.created().laser_stats());
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "CreateModel: no result");
  return out;
}

fixture::ModelInfo Client::model_info(const std::string& name) {
  v1::GetModelRequest req;
  req.set_name(name);
  req.set_info_only(true);
  v1::Model res;
  impl_->unary("GetModel", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->GetModel(&c, req, &res); });
  return wire::from_proto(res.info());
}

fixture::AprioriModel Client::model(const std::string& name) {
  v1::GetModelRequest req;
  req.set_name(name);
  v1::Model res;
  impl_->unary("GetModel", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->GetModel(&c, req, &res); });
  fixture::AprioriModel m;
  m.mesh = wire::from_proto(res.mesh(), "mesh");
  m.points = wire::from_proto(res.points(), "points");
  m.curve = wire::from_proto(res.curve(), "curve");
  m.curve_digitized = wire::from_proto(res.curve_digitized(), "curve_digitized");
  m.curve_fit_rms = res.info().curve_fit_rms_mm();
  return m;
}

std::vector<fixture::ModelInfo> Client::list_models() {
  v1::ListModelsRequest req;
  v1::ListModelsResponse res;
  impl_->unary("ListModels", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->ListModels(&c, req, &res); });
  std::vector<fixture::ModelInfo> out;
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

fixture::FixtureVersion Client::update_fixture(const std::string& name,
                                               const geometry::PointSet& scan,
                                               const registration::ProgressCallback& progress) {
  v1::UpdateFixtureRequest req;
  req.set_name(name);
  wire::to_proto(scan, req.mutable_scan());
  fixture::FixtureVersion out;
  bool got = false;
  impl_->job<v1::FixtureEvent>(
      "UpdateFixture", false,
      [&](grpc::ClientContext& c) { return impl_->fixtures->UpdateFixture(&c, req); },
      [&](const v1::FixtureEvent& e) {
        if (e.has_progress()) return !progress || progress(wire::from_proto(e.progress()));
        out = wire::from_proto(e.version(), "version");
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "UpdateFixture: no result");
  return out;
}

fixture::FixtureVersion Client::get_fixture(const std::string& name, int version) {
  v1::GetFixtureRequest req;
  req.set_name(name);
  req.set_version(version);
  v1::FixtureVersion res;
  impl_->unary("GetFixture", true,
               [&](grpc::ClientContext& c) { return impl_->fixtures->GetFixture(&c, req, &res); });
  return wire::from_proto(res, "version");
}

int Client::watch_fixture(const std::string& name, int after_version,
                          const std::function<bool(const fixture::FixtureVersion&)>& on_version,
                          const WatchOptions& w) {
  int last = after_version;
  auto stopped = [&] { return w.stop && w.stop->load(); };
  while (!stopped()) {
    grpc::ClientContext c;
    impl_->prepare(c, 0.0);
    v1::WatchFixtureRequest req;
    req.set_name(name);
    req.set_after_version(last);
    auto reader = impl_->fixtures->WatchFixture(&c, req);
    // The stream blocks in Read; a small thread turns `stop` into a cancel.
    std::atomic<bool> done{false};
    std::thread canceller;
    if (w.stop) {
      canceller = std::thread([&] {
        while (!done.load() && !stopped())
          std::this_thread::sleep_for(std::chrono::milliseconds(200));
        if (!done.load()) c.TryCancel();
      });
    }
    v1::FixtureVersion m;
    bool keep_going = true;
    std::exception_ptr failure;  // rethrown once the stream is closed and the thread joined
    while (keep_going && reader->Read(&m)) {
      try {
        const fixture::FixtureVersion v = wire::from_proto(m, "version");
        last = v.version;
        keep_going = on_version(v);
      } catch (...) {
        failure = std::current_exception();
        keep_going = false;
      }
    }
    if (!keep_going) c.TryCancel();
    const grpc::Status s = reader->Finish();
    done.store(true);
    if (canceller.joinable()) canceller.join();
    if (failure) std::rethrow_exception(failure);
    if (!keep_going || stopped()) break;
    if (s.error_code() != grpc::StatusCode::UNAVAILABLE && s.error_code() != grpc::StatusCode::OK)
      fail(s, "WatchFixture");
    std::this_thread::sleep_for(std::chrono::duration<double>(w.reconnect_delay_s));
  }
  return last;
}

}  // namespace vfreg::client
