// The in-process backend: the engine and a ModelStore in a directory.

#include <chrono>
#include <thread>

#include "backend.hpp"
#include "vfreg/fixture/directory_store.hpp"
#include "vfreg/fixture/provisional.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::cli {
namespace {

[[noreturn]] void fail_store(const fixture::StoreError& e) {
  throw Failure{e.kind() == fixture::StoreError::Kind::invalid_name ? kUsage : kBadInput, e.what()};
}

[[noreturn]] void fail_registration(const registration::RegistrationError& e, const char* what) {
  throw Failure{e.kind() == registration::RegistrationError::Kind::invalid_input
                    ? kBadInput
                    : kRegistrationFailed,
                std::string(what) + e.what()};
}

class LocalBackend final : public Backend {
 public:
  explicit LocalBackend(const GlobalOptions& g) : path_(store_path(g)) {}

  registration::RegistrationResult register_points(const geometry::PointSet& X,
                                                   const geometry::PointSet& Y,
                                                   const registration::ModeOptions& o) override {
    try {
      return registration::register_by_mode(X, Y, o);
    } catch (const registration::RegistrationError& e) {
      fail_registration(e, "registration failed: ");
    }
  }

  geometry::Points apply(const registration::Transform& t, const geometry::Points& z) override {
    return t.apply(z);
  }

  client::ModelCreated create_model(const std::string& name, const geometry::TriangleMesh& mesh,
                                    const geometry::Points& curve, const geometry::PointSet* laser,
                                    const fixture::ModelOptions& o) override {
    fixture::ModelStore& s = store();
    try {
      s.info(name);
      throw Failure{kBadInput, "model '" + name + "' exists already"};
    } catch (const fixture::StoreError& e) {
      if (e.kind() != fixture::StoreError::Kind::not_found) fail_store(e);
    }
    fixture::AprioriModel m;
    try {
      m = fixture::build_model(mesh, curve, laser, o);
    } catch (const registration::RegistrationError& e) {
      throw Failure{kRegistrationFailed,
                    std::string("laser scan registration failed: ") + e.what()};
    } catch (const std::invalid_argument& e) {
      throw Failure{kBadInput, e.what()};
    }
    try {
      s.create(name, m);
      return {s.info(name), m.laser_stats};
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
  }

  std::vector<fixture::ModelInfo> list_models() override {
    try {
      return store().list();
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
  }

  fixture::ModelInfo model_info(const std::string& name) override {
    try {
      return store().info(name);
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
  }

  fixture::AprioriModel model(const std::string& name) override {
    try {
      return store().model(name);
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
  }

  void delete_model(const std::string& name) override {
    try {
      store().remove(name);
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
  }

  fixture::FixtureVersion update_fixture(const std::string& name, const geometry::PointSet& scan,
                                         const registration::ProgressCallback& p,
                                         const client::UpdateFixtureOptions& options) override {
    fixture::AprioriModel model;
    try {
      model = store().model(name);
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
    fixture::UpdateOptions o;
    o.dreg.progress = p;
    fixture::FixtureVersion v;
    try {
      v = options.provisional ? fixture::update_provisional(model, scan, 0, o)
                              : fixture::update_fixture(model, scan, 0, o);
    } catch (const registration::RegistrationError& e) {
      throw Failure{kRegistrationFailed, std::string("registration failed: ") + e.what()};
    }
    try {
      v.version = store().add_version(name, v);
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
    return v;
  }

  fixture::FixtureVersion get_fixture(const std::string& name, int version) override {
    try {
      return store().version(name, version);
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
  }

  // The store has no notifications: look for new versions twice a second.
  void watch(const std::string& name, int after,
             const std::function<bool(const fixture::FixtureVersion&)>& on_version) override {
    try {
      for (int last = after;;) {
        for (const int latest = store().latest_version(name); last < latest;)
          if (!on_version(store().version(name, ++last))) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      }
    } catch (const fixture::StoreError& e) {
      fail_store(e);
    }
  }

 private:
  fixture::ModelStore& store() {
    if (!store_) {
      try {
        store_ = std::make_unique<fixture::DirectoryStore>(path_);
      } catch (const fixture::StoreError& e) {
        throw Failure{kBadInput, std::string("--store: ") + e.what()};
      }
    }
    return *store_;
  }

  std::string path_;
  std::unique_ptr<fixture::ModelStore> store_;
};

}  // namespace

std::unique_ptr<Backend> make_local_backend(const GlobalOptions& g) {
  return std::make_unique<LocalBackend>(g);
}

}  // namespace vfreg::cli
