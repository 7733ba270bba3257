#pragma once
// vfreg_client: typed calls to a vfreg-server. Each call has a deadline; the idempotent ones
// (health, Apply, GetModel, ListModels, GetFixture, and Register before its first event) are
// retried on UNAVAILABLE with a growing pause; errors come back as ClientError with the gRPC code
// and the server's message. watch_fixture reconnects by itself and resumes after the last version
// it delivered.

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vfreg/client/channel.hpp"
#include "vfreg/fixture/model_store.hpp"
#include "vfreg/registration/by_mode.hpp"

namespace vfreg::client {

struct ModelCreated {
  fixture::ModelInfo info;
  std::optional<registration::RegistrationStats> laser_stats;
};

struct WatchOptions {
  double reconnect_delay_s = 0.5;           // pause before reconnecting after a lost stream
  const std::atomic<bool>* stop = nullptr;  // set it to end the watch (checked every ~0.2 s)
};

class Client {
 public:
  // Throws ClientError(INVALID_ARGUMENT) if a TLS file cannot be read. Connects lazily.
  explicit Client(ClientOptions options);
  ~Client();

  // True when the server (or one of its services, by full name) is serving.
  bool health(const std::string& service = "");

  // options.progress sees each iteration; returning false cancels the job on the server.
  registration::RegistrationResult register_points(const geometry::PointSet& fixed,
                                                   const geometry::PointSet& moving,
                                                   const registration::ModeOptions& options,
                                                   bool correspondences = false);
  geometry::Points apply(const registration::Transform& transform, const geometry::Points& points);

  // options.dreg.progress as above. A null laser scan: the curve is in the model frame.
  ModelCreated create_model(const std::string& name, const geometry::TriangleMesh& mesh,
                            const geometry::Points& curve_digitized,
                            const geometry::PointSet* laser_scan,
                            const fixture::ModelOptions& options);
  fixture::ModelInfo model_info(const std::string& name);
  fixture::AprioriModel model(const std::string& name);  // mesh, P_a, C_a, C_dig_a
  std::vector<fixture::ModelInfo> list_models();
  void delete_model(const std::string& name);

  fixture::FixtureVersion update_fixture(const std::string& name, const geometry::PointSet& scan,
                                         const registration::ProgressCallback& progress = {});
  fixture::FixtureVersion get_fixture(const std::string& name, int version = 0);

  // Calls on_version for each version after `after_version`, in order, until it returns false,
  // options.stop is set, or the server answers something other than UNAVAILABLE (thrown; e.g.
  // NOT_FOUND when the model is deleted). Returns the last version delivered.
  int watch_fixture(const std::string& name, int after_version,
                    const std::function<bool(const fixture::FixtureVersion&)>& on_version,
                    const WatchOptions& options = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfreg::client
