// The server backend: every call through vfreg_client, gRPC codes turned into exit codes.

#include <fstream>

#include "backend.hpp"
#include "vfreg/service/engine_wire.hpp"

namespace vfreg::cli {
namespace {

// The client speaks the wire's records; the commands, the engine's (as the local backend).
registration::RegistrationResult engine_result(client::Registered&& r) {
  return {wire::from_proto(r.transform, "result.transform"), std::move(r.moved),
          std::move(r.correspondences), std::move(r.stats), std::move(r.fit_check)};
}

fixture::FixtureVersion engine_version(client::FixtureVersion&& v) {
  fixture::FixtureVersion e;
  e.version = v.version;
  e.points = std::move(v.points);
  e.curve = std::move(v.curve);
  e.mesh = std::move(v.mesh);
  e.correspondences = std::move(v.correspondences);
  e.stats = std::move(v.stats);
  e.fit_check = std::move(v.fit_check);
  e.provisional = v.provisional;
  e.curve_confidence_mm = std::move(v.curve_confidence_mm);
  e.vertex_confidence_mm = std::move(v.vertex_confidence_mm);
  return e;
}

fixture::AprioriModel engine_model(client::Model&& m) {
  fixture::AprioriModel e;
  e.mesh = std::move(m.mesh);
  e.points = std::move(m.points);
  e.curve = std::move(m.curve);
  e.curve_digitized = std::move(m.curve_digitized);
  e.curve_fit_rms = m.info.curve_fit_rms;
  return e;
}

template <class F>
auto call(const std::string& server, F&& f) {
  try {
    return f();
  } catch (const client::ClientError& e) {
    using grpc::StatusCode;
    switch (e.code()) {
      case StatusCode::UNAVAILABLE:
      case StatusCode::DEADLINE_EXCEEDED:
        throw Failure{kServerUnreachable, "server " + server + ": " + e.what()};
      case StatusCode::RESOURCE_EXHAUSTED:
        throw Failure{kServerUnreachable, "server " + server + " is busy: " + e.what()};
      case StatusCode::UNAUTHENTICATED:
      case StatusCode::PERMISSION_DENIED:
        throw Failure{kUsage, std::string(e.what()) + " (see --token-file)"};
      case StatusCode::INVALID_ARGUMENT:
      case StatusCode::NOT_FOUND:
      case StatusCode::ALREADY_EXISTS:
      case StatusCode::DATA_LOSS:
        throw Failure{kBadInput, e.what()};
      default:
        throw Failure{kRegistrationFailed, e.what()};
    }
  }
}

class RemoteBackend final : public Backend {
 public:
  explicit RemoteBackend(const GlobalOptions& g) : server_(g.server), client_(make(g)) {}

  registration::RegistrationResult register_points(const geometry::PointSet& X,
                                                   const geometry::PointSet& Y,
                                                   const registration::ModeOptions& o) override {
    return call(server_, [&] { return engine_result(client_.register_points(X, Y, o)); });
  }
  geometry::Points apply(const registration::Transform& t, const geometry::Points& z) override {
    v1::Transform m;
    wire::to_proto(t, &m);
    return call(server_, [&] { return client_.apply(m, z); });
  }
  client::ModelCreated create_model(const std::string& name, const geometry::TriangleMesh& mesh,
                                    const geometry::Points& curve, const geometry::PointSet* laser,
                                    const fixture::ModelOptions& o) override {
    return call(server_,
                [&] { return client_.create_model(name, mesh, curve, laser, o, o.dreg.progress); });
  }
  std::vector<fixture::ModelInfo> list_models() override {
    return call(server_, [&] { return client_.list_models(); });
  }
  fixture::ModelInfo model_info(const std::string& name) override {
    return call(server_, [&] { return client_.model_info(name); });
  }
  fixture::AprioriModel model(const std::string& name) override {
    return call(server_, [&] { return engine_model(client_.model(name)); });
  }
  void delete_model(const std::string& name) override {
    call(server_, [&] { client_.delete_model(name); });
  }
  fixture::FixtureVersion update_fixture(const std::string& name, const geometry::PointSet& scan,
                                         const registration::ProgressCallback& p,
                                         const client::UpdateFixtureOptions& options) override {
    return call(server_,
                [&] { return engine_version(client_.update_fixture(name, scan, p, options)); });
  }
  fixture::FixtureVersion get_fixture(const std::string& name, int version) override {
    return call(server_, [&] { return engine_version(client_.get_fixture(name, version)); });
  }
  void watch(const std::string& name, int after,
             const std::function<bool(const fixture::FixtureVersion&)>& on_version) override {
    call(server_, [&] {
      client_.watch_fixture(name, after, [&](const client::FixtureVersion& v) {
        return on_version(engine_version(client::FixtureVersion(v)));
      });
    });
  }

 private:
  static client::Client make(const GlobalOptions& g) {
    try {
      return client::Client(client_options(g));
    } catch (const client::ClientError& e) {
      throw Failure{kUsage, e.what()};
    }
  }

  std::string server_;
  client::Client client_;
};

}  // namespace

std::unique_ptr<Backend> make_local_backend(const GlobalOptions& g);

client::ClientOptions client_options(const GlobalOptions& g) {
  client::ClientOptions o;
  o.target = g.server;
  o.tls_ca = g.tls_ca;
  if (!g.token_file.empty()) {
    std::ifstream in(g.token_file);
    std::getline(in, o.token);
    const auto b = o.token.find_first_not_of(" \t\r"), e = o.token.find_last_not_of(" \t\r");
    if (!in || b == std::string::npos)
      throw Failure{kUsage, "--token-file: " + g.token_file + ": cannot read a token"};
    o.token = o.token.substr(b, e - b + 1);
  }
  return o;
}

std::unique_ptr<Backend> make_backend(const GlobalOptions& g) {
  if (g.server.empty()) return make_local_backend(g);
  return std::make_unique<RemoteBackend>(g);
}

}  // namespace vfreg::cli
