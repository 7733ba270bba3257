#include "vfreg/client/fixture_link.hpp"

#include <algorithm>

#include "grpc/health/v1/health.grpc.pb.h"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::client {
namespace {

namespace v1 = ::vfreg::v1;

FixtureData decode(const v1::FixtureVersion& m) {
  FixtureData f;
  f.name = m.name();
  f.version = m.version();
  f.mesh = wire::from_proto(m.mesh(), "version.mesh");
  f.curve = wire::from_proto(m.curve(), "version.curve");
  f.curve_confidence_mm =
      wire::errors_from_proto(m.curve_confidence_mm(), f.curve.rows(), "version.curve_confidence_mm");
  return f;
}

bool retryable(grpc::StatusCode c) {
  return c == grpc::StatusCode::UNAVAILABLE || c == grpc::StatusCode::DEADLINE_EXCEEDED ||
         c == grpc::StatusCode::INTERNAL || c == grpc::StatusCode::UNKNOWN;
}

}  // namespace

struct FixtureLink::Impl {
  explicit Impl(ClientOptions o) : channel(std::move(o)) {}
  Channel channel;
  std::unique_ptr<v1::Fixtures::Stub> fixtures = v1::Fixtures::NewStub(channel.get());
  std::unique_ptr<grpc::health::v1::Health::Stub> health =
      grpc::health::v1::Health::NewStub(channel.get());
};

FixtureLink::FixtureLink(ClientOptions options)
    : impl_(std::make_unique<Impl>(std::move(options))) {}
FixtureLink::~FixtureLink() = default;

bool FixtureLink::health() {
  grpc::health::v1::HealthCheckRequest req;
  grpc::health::v1::HealthCheckResponse res;
  grpc::ClientContext c;
  impl_->channel.prepare(c, std::min(impl_->channel.options().call_timeout_s, 5.0));
  const grpc::Status s = impl_->health->Check(&c, req, &res);
  return s.ok() && res.status() == grpc::health::v1::HealthCheckResponse::SERVING;
}

FixtureData FixtureLink::model(const std::string& name) {
  v1::GetModelRequest req;
  req.set_name(name);
  v1::Model res;
  impl_->channel.unary("GetModel", true,
                       [&](grpc::ClientContext& c) { return impl_->fixtures->GetModel(&c, req, &res); });
  FixtureData f;
  f.name = name;
  f.mesh = wire::from_proto(res.mesh(), "model.mesh");
  f.curve = wire::from_proto(res.curve(), "model.curve");
  return f;
}

FixtureData FixtureLink::get_fixture(const std::string& name, int version) {
  v1::GetFixtureRequest req;
  req.set_name(name);
  req.set_version(version);
  v1::FixtureVersion res;
  impl_->channel.unary("GetFixture", true, [&](grpc::ClientContext& c) {
    return impl_->fixtures->GetFixture(&c, req, &res);
  });
  return decode(res);
}

FixtureData FixtureLink::update_fixture(const std::string& name, const geometry::PointSet& scan,
                                        const std::function<void(const UpdateProgress&)>& progress,
                                        const std::atomic<bool>* cancel) {
  v1::UpdateFixtureRequest req;
  req.set_name(name);
  wire::to_proto(scan, req.mutable_scan());
  FixtureData out;
  bool got = false;
  impl_->channel.job<v1::FixtureEvent>(
      "UpdateFixture", false,
      [&](grpc::ClientContext& c) { return impl_->fixtures->UpdateFixture(&c, req); },
      [&](const v1::FixtureEvent& e) {
        if (e.has_progress()) {
          if (progress) progress({e.progress().iteration(), e.progress().sigma2()});
          return !(cancel && cancel->load());
        }
        out = decode(e.version());
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "UpdateFixture: no result");
  return out;
}

int FixtureLink::watch(const std::string& name, int after_version,
                       const std::function<bool(FixtureData&&)>& on_version,
                       const LinkWatchOptions& w) {
  int last = after_version;
  double backoff = w.first_backoff_s;
  auto stopped = [&] { return w.stop && w.stop->load(); };
  auto pause = [&](double seconds) {  // interruptible by stop
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!stopped() && std::chrono::steady_clock::now() < end)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  while (!stopped()) {
    grpc::ClientContext c;
    impl_->channel.prepare(c, 0.0);
    v1::WatchFixtureRequest req;
    req.set_name(name);
    req.set_after_version(last);
    auto reader = impl_->fixtures->WatchFixture(&c, req);
    // Read blocks; a small thread turns `stop` into a cancel.
    std::atomic<bool> done{false};
    std::thread canceller([&] {
      while (!done.load() && !stopped()) std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (!done.load()) c.TryCancel();
    });
    v1::FixtureVersion m;
    bool keep_going = true, any = false;
    std::exception_ptr failure;  // from on_version: thrown once the stream and the thread are done
    while (keep_going && reader->Read(&m)) {
      any = true;
      FixtureData f;
      try {
        f = decode(m);
      } catch (const wire::WireError& e) {  // a version that cannot be read: skipped, said so
        last = m.version();
        if (w.on_bad_version) w.on_bad_version(m.version(), e.what());
        continue;
      }
      last = f.version;
      try {
        keep_going = on_version(std::move(f));
      } catch (...) {
        failure = std::current_exception();
        keep_going = false;
      }
    }
    if (!keep_going) c.TryCancel();
    const grpc::Status s = reader->Finish();
    done.store(true);
    canceller.join();
    if (failure) std::rethrow_exception(failure);
    if (!keep_going || stopped()) break;
    if (!retryable(s.error_code()) && s.error_code() != grpc::StatusCode::OK) fail(s, "WatchFixture");
    if (w.on_disconnect) w.on_disconnect(s.ok() ? "stream ended" : s.error_message());
    if (any) backoff = w.first_backoff_s;
    pause(backoff);
    backoff = std::min(backoff * 2.0, w.max_backoff_s);
  }
  return last;
}

}  // namespace vfreg::client
