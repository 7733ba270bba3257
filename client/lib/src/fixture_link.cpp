#include "vfreg/client/fixture_link.hpp"

#include <algorithm>

#include "fixture_decode.hpp"
#include "grpc/health/v1/health.grpc.pb.h"
#include "vfreg/client/undecodable_version.hpp"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::client {
namespace {

namespace v1 = ::vfreg::v1;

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
  impl_->channel.unary("GetModel", true, [&](grpc::ClientContext& c) {
    return impl_->fixtures->GetModel(&c, req, &res);
  });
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
  try {
    return decode_fixture_data(res);
  } catch (const wire::WireError& e) {  // which version, as the watch's on_bad_version says
    throw UndecodableVersion(res.version(), e.what());
  }
}

FixtureData FixtureLink::update_fixture(const std::string& name, const geometry::PointSet& scan,
                                        const std::function<void(const UpdateProgress&)>& progress,
                                        const std::atomic<bool>* cancel,
                                        const UpdateFixtureOptions& options) {
  v1::UpdateFixtureRequest req;
  req.set_name(name);
  req.set_provisional(options.provisional);
  wire::to_proto(scan, req.mutable_scan());
  FixtureData out;
  bool got = false;
  impl_->channel.job<v1::FixtureEvent>(
      "UpdateFixture", false,
      [&](grpc::ClientContext& c) { return impl_->fixtures->UpdateFixture(&c, req); },
      [&](const v1::FixtureEvent& e) {
        if (e.has_progress()) {
          const auto& p = e.progress();  // the call's count (older servers: `iteration`)
          if (progress)
            progress({p.call_iteration() > 0 ? p.call_iteration() : p.iteration(), p.sigma2()});
          return !(cancel && cancel->load());
        }
        out = decode_fixture_data(e.version());
        got = true;
        return true;
      });
  if (!got) throw ClientError(grpc::StatusCode::INTERNAL, "UpdateFixture: no result");
  return out;
}

int FixtureLink::watch(const std::string& name, int after_version,
                       const std::function<bool(FixtureData&&)>& on_version,
                       const LinkWatchOptions& w) {
  return watch_versions(
      impl_->channel, name, after_version,
      [&](const v1::FixtureVersion& m) {
        FixtureData f;
        try {
          f = decode_fixture_data(m);
        } catch (const wire::WireError& e) {  // a version that cannot be read: skipped, said so
          if (w.on_bad_version) w.on_bad_version(m.version(), e.what());
          return true;
        }
        return on_version(std::move(f));
      },
      w);
}

}  // namespace vfreg::client
