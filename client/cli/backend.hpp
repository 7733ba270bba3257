#pragma once
// Where a `vfreg` subcommand's work runs: in process with a local model store (--local, the
// default), or on a vfreg-server (--server). Both give the same results, so every subcommand
// prints the same output either way. Errors come out as Failure with the exit code.

#include <functional>
#include <memory>

#include "cli_common.hpp"
#include "vfreg/client/client.hpp"
#include "vfreg/fixture/model_store.hpp"
#include "vfreg/registration/by_mode.hpp"

namespace vfreg::cli {

class Backend {
 public:
  virtual ~Backend() = default;

  virtual registration::RegistrationResult register_points(
      const geometry::PointSet& fixed, const geometry::PointSet& moving,
      const registration::ModeOptions& options) = 0;
  virtual geometry::Points apply(const registration::Transform& t, const geometry::Points& z) = 0;

  virtual client::ModelCreated create_model(const std::string& name,
                                            const geometry::TriangleMesh& mesh,
                                            const geometry::Points& curve,
                                            const geometry::PointSet* laser_scan,
                                            const fixture::ModelOptions& options) = 0;
  virtual std::vector<fixture::ModelInfo> list_models() = 0;
  virtual fixture::ModelInfo model_info(const std::string& name) = 0;
  virtual fixture::AprioriModel model(const std::string& name) = 0;  // mesh, P_a, C_a, C_dig_a
  virtual void delete_model(const std::string& name) = 0;

  // options.provisional: a batch's lighter version (--local: always cold, the store keeps no
  // pose to warm from).
  virtual fixture::FixtureVersion update_fixture(const std::string& name,
                                                 const geometry::PointSet& scan,
                                                 const registration::ProgressCallback& p,
                                                 const client::UpdateFixtureOptions& options) = 0;
  virtual fixture::FixtureVersion get_fixture(const std::string& name, int version) = 0;
  // Calls on_version for each version after `after` as it is made, until it returns false.
  virtual void watch(const std::string& name, int after,
                     const std::function<bool(const fixture::FixtureVersion&)>& on_version) = 0;
};

// The local store backend, or a client of g.server. Failure(kUsage) for unreadable TLS files.
std::unique_ptr<Backend> make_backend(const GlobalOptions& g);

// The client options --server, --token-file and --tls-ca make.
client::ClientOptions client_options(const GlobalOptions& g);

}  // namespace vfreg::cli
