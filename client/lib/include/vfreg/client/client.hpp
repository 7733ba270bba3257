#pragma once
// vfreg_client: typed calls to a vfreg-server. Each call has a deadline; the idempotent ones
// (health, Apply, GetModel, ListModels, GetFixture, and Register before its first event) are
// retried on UNAVAILABLE with a growing pause; errors come back as ClientError with the gRPC code
// and the server's message. watch_fixture reconnects by itself and resumes after the last version
// it delivered. It speaks vfreg::api and geometry only: a scan tool that links it carries none of
// the registration engine (examples/scan_tool.cpp).

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "vfreg/api/model_options.hpp"
#include "vfreg/api/registration_options.hpp"
#include "vfreg/client/channel.hpp"
#include "vfreg/client/fixture_watch.hpp"
#include "vfreg/client/records.hpp"
#include "vfreg/client/update_options.hpp"

namespace vfreg::client {

class Client {
 public:
  // Throws ClientError(INVALID_ARGUMENT) if a TLS file cannot be read. Connects lazily.
  explicit Client(ClientOptions options);
  ~Client();

  // True when the server (or one of its services, by full name) is serving.
  bool health(const std::string& service = "");

  // options.progress sees each iteration; returning false cancels the job on the server.
  Registered register_points(const geometry::PointSet& fixed, const geometry::PointSet& moving,
                             const api::RegistrationOptions& options, bool correspondences = false);
  geometry::Points apply(const v1::Transform& transform, const geometry::Points& points);

  // `progress` as above (T1's iterations). A null laser scan: the curve is in the model frame.
  ModelCreated create_model(const std::string& name, const geometry::TriangleMesh& mesh,
                            const geometry::Points& curve_digitized,
                            const geometry::PointSet* laser_scan, const api::ModelOptions& options,
                            const api::ProgressCallback& progress = {});
  api::ModelInfo model_info(const std::string& name);
  Model model(const std::string& name);  // mesh, P_a, C_a, C_dig_a
  std::vector<api::ModelInfo> list_models();
  void delete_model(const std::string& name);

  // A new version from the scan; options.provisional asks for a batch's lighter one.
  FixtureVersion update_fixture(const std::string& name, const geometry::PointSet& scan,
                                const api::ProgressCallback& progress = {},
                                const UpdateFixtureOptions& options = {});
  FixtureVersion get_fixture(const std::string& name, int version = 0);

  // Calls on_version for each version after `after_version`, in order, until it returns false or
  // options.stop is set, through watch_versions (fixture_watch.hpp): a lost stream reconnects and
  // resumes; a permanent error ends it (thrown; e.g. NOT_FOUND when the model is deleted), as does
  // an exception from on_version or a version that cannot be decoded. Returns the last version.
  int watch_fixture(const std::string& name, int after_version,
                    const std::function<bool(const FixtureVersion&)>& on_version,
                    const WatchOptions& options = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfreg::client
