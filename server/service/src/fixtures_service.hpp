#pragma once
// vfreg.v1.Fixtures: models and fixture versions in a ModelStore (whichever it is). Builds and
// updates run on the scheduler; watchers wake on every new version, whether made here or, on a
// shared store, through another replica, and end when the server stops or the client leaves.
// A provisional update (a batch of an exploration under way, issue 29) warm-starts from the
// model's latest version where that is a provisional one made here: its pose is kept in memory
// per model, not in the store, so after a restart or on another replica the batch starts cold.

#include <atomic>
#include <condition_variable>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "call.hpp"
#include "vfreg/fixture/model_store.hpp"
#include "vfreg/fixture/provisional.hpp"
#include "vfreg/service/engine_wire.hpp"
#include "vfreg/service/scheduler.hpp"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/wire/convert.hpp"

namespace vfreg::service {

class FixturesService final : public v1::Fixtures::Service {
 public:
  FixturesService(fixture::ModelStore& store, Scheduler& scheduler, const Security& security,
                  const wire::Limits& limits, double wide_field_mm)
      : store_(store),
        scheduler_(scheduler),
        security_(security),
        limits_(limits),
        wide_field_mm_(wide_field_mm) {
    store_.on_change([this] { changed(); });
  }
  ~FixturesService() override { store_.on_change(nullptr); }

  grpc::Status CreateModel(grpc::ServerContext* context, const v1::CreateModelRequest* request,
                           grpc::ServerWriter<v1::ModelEvent>* writer) override;
  grpc::Status GetModel(grpc::ServerContext* context, const v1::GetModelRequest* request,
                        v1::Model* response) override;
  grpc::Status ListModels(grpc::ServerContext* context, const v1::ListModelsRequest* request,
                          v1::ListModelsResponse* response) override;
  grpc::Status DeleteModel(grpc::ServerContext* context, const v1::DeleteModelRequest* request,
                           v1::DeleteModelResponse* response) override;
  grpc::Status UpdateFixture(grpc::ServerContext* context, const v1::UpdateFixtureRequest* request,
                             grpc::ServerWriter<v1::FixtureEvent>* writer) override;
  grpc::Status GetFixture(grpc::ServerContext* context, const v1::GetFixtureRequest* request,
                          v1::FixtureVersion* response) override;
  grpc::Status WatchFixture(grpc::ServerContext* context, const v1::WatchFixtureRequest* request,
                            grpc::ServerWriter<v1::FixtureVersion>* writer) override;

  // Ends every watch stream (server shutdown).
  void stop();
  int watchers() const { return watchers_.load(); }  // WatchFixture streams open now

 private:
  void changed();  // a model or version was written or removed: wake the watchers
  // The warm start of the model's latest version, where it is a provisional one made here.
  std::optional<fixture::WarmStart> warm_start(const std::string& name);
  // After a version is stored: the next batch warm-starts from it (provisional) or cold (final).
  void remember(const std::string& name, const fixture::FixtureVersion& v);
  void forget(const std::string& name);  // the model is gone
  // A provisional job just queued: withdraws the model's older one still queued (or this one,
  // where a newer one is queued already), which ends ABORTED.
  void supersede(const std::string& name, const std::shared_ptr<Job>& job);

  fixture::ModelStore& store_;
  Scheduler& scheduler_;
  const Security& security_;
  wire::Limits limits_;
  double wide_field_mm_;  // UpdateOptions::wide_beta_mm
  std::mutex watch_mutex_;
  std::condition_variable watch_cv_;
  long long generation_ = 0;
  bool stopping_ = false;
  std::atomic<int> watchers_{0};
  struct Warm {
    int version = 0;  // the provisional version it belongs to
    fixture::WarmStart start;
  };
  std::mutex provisional_mutex_;
  std::map<std::string, Warm> warm_;                  // per model
  std::map<std::string, std::weak_ptr<Job>> queued_;  // its provisional job queued last
};

}  // namespace vfreg::service
