#include "fixtures_service.hpp"

#include <spdlog/spdlog.h>

#include "requests.hpp"
#include "streamed_job.hpp"
#include "vfreg/fixture/update.hpp"

namespace vfreg::service {

void FixturesService::changed() {
  {
    std::lock_guard lock(watch_mutex_);
    ++generation_;
  }
  watch_cv_.notify_all();
}

void FixturesService::stop() {
  {
    std::lock_guard lock(watch_mutex_);
    stopping_ = true;
  }
  watch_cv_.notify_all();
}

std::optional<fixture::WarmStart> FixturesService::warm_start(const std::string& name) {
  const int latest = store_.latest_version(name);
  std::lock_guard lock(provisional_mutex_);
  const auto it = warm_.find(name);
  if (it == warm_.end() || it->second.version != latest) return std::nullopt;
  return it->second.start;
}

void FixturesService::remember(const std::string& name, const fixture::FixtureVersion& v) {
  const std::optional<fixture::WarmStart> start =
      v.provisional ? fixture::warm_start_of(v) : std::nullopt;
  std::lock_guard lock(provisional_mutex_);
  const auto it = warm_.find(name);
  if (it != warm_.end() && it->second.version > v.version) return;  // a later one came first
  if (start)
    warm_[name] = {v.version, *start};
  else if (it != warm_.end())
    warm_.erase(it);
}

void FixturesService::forget(const std::string& name) {
  std::lock_guard lock(provisional_mutex_);
  warm_.erase(name);
  queued_.erase(name);
}

void FixturesService::supersede(const std::string& name, const std::shared_ptr<Job>& job) {
  std::shared_ptr<Job> older;
  {
    std::lock_guard lock(provisional_mutex_);
    std::weak_ptr<Job>& slot = queued_[name];
    older = slot.lock();
    if (older && older->sequence() > job->sequence()) {
      older = job;  // queued after it, but a newer one got here first
    } else {
      slot = job;
    }
  }
  if (older)
    scheduler_.withdraw(older, "superseded by a newer provisional update of model '" + name +
                                   "' while it was queued: it never ran, nothing was stored");
}

grpc::Status FixturesService::CreateModel(grpc::ServerContext* context,
                                          const v1::CreateModelRequest* request,
                                          grpc::ServerWriter<v1::ModelEvent>* writer) {
  Call call(context, "CreateModel", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  struct State {
    CreateModelInput in;
    std::optional<registration::RegistrationStats> laser_stats;
    fixture::ModelInfo info;
  };
  auto st = std::make_shared<State>();
  const std::string name = request->name();
  try {
    st->in = read_request(*request, limits_);
    bool exists = true;
    try {
      store_.info(name);
    } catch (const fixture::StoreError& e) {
      if (e.kind() != fixture::StoreError::Kind::not_found) throw;
      exists = false;
    }
    if (exists)
      throw fixture::StoreError(fixture::StoreError::Kind::exists,
                                "model '" + name + "' exists already");
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  auto work = [this, st, name](Job& job) {
    fixture::ModelOptions o = st->in.options;
    o.dreg.progress = [&job](const registration::IterationInfo& i) {
      job.report(i);
      return !job.cancelled();
    };
    const fixture::AprioriModel m = fixture::build_model(
        st->in.mesh, st->in.curve, st->in.laser.size() ? &st->in.laser : nullptr, o);
    if (!job.commit()) return;  // from here the call answers OK: watchers may see the model
    store_.create(name, m);
    st->laser_stats = m.laser_stats;
    st->info = store_.info(name);
    changed();
  };
  const grpc::Status status = run_streamed(scheduler_, context, writer, call, work,
                                           {.plain = "",
                                            .field_beta_mm = st->in.options.dreg.beta_mm,
                                            .bend_beta_mm = st->in.options.dreg.bend_beta_mm});
  if (!status.ok()) return call.finish(status);
  v1::ModelEvent event;
  wire::to_proto(st->info, event.mutable_created()->mutable_info());
  if (st->laser_stats)
    wire::to_proto(*st->laser_stats, event.mutable_created()->mutable_laser_stats());
  call.sent(event.ByteSizeLong());
  writer->Write(event);
  return call.finish(grpc::Status::OK);
}

grpc::Status FixturesService::GetModel(grpc::ServerContext* context,
                                       const v1::GetModelRequest* request, v1::Model* response) {
  Call call(context, "GetModel", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  try {
    require_name(request->name());
    wire::to_proto(store_.info(request->name()), response->mutable_info());
    if (request->info_only()) return call.finish(grpc::Status::OK);
    const fixture::AprioriModel m = store_.model(request->name());
    wire::to_proto(m.mesh, response->mutable_mesh());
    wire::to_proto(m.points, response->mutable_points());
    wire::to_proto(m.curve, response->mutable_curve());
    wire::to_proto(m.curve_digitized, response->mutable_curve_digitized());
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  call.sent(response->ByteSizeLong());
  return call.finish(grpc::Status::OK);
}

grpc::Status FixturesService::ListModels(grpc::ServerContext* context,
                                         const v1::ListModelsRequest* request,
                                         v1::ListModelsResponse* response) {
  Call call(context, "ListModels", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  try {
    std::vector<fixture::ModelInfo> models;
    std::vector<std::string> aside;
    models = store_.list(&aside);
    for (const auto& a : aside) spdlog::error("model store: {}", a);
    for (const auto& i : models) wire::to_proto(i, response->add_models());
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  call.sent(response->ByteSizeLong());
  return call.finish(grpc::Status::OK);
}

grpc::Status FixturesService::DeleteModel(grpc::ServerContext* context,
                                          const v1::DeleteModelRequest* request,
                                          v1::DeleteModelResponse*) {
  Call call(context, "DeleteModel", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  try {
    require_name(request->name());
    store_.remove(request->name());
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  forget(request->name());
  changed();
  return call.finish(grpc::Status::OK);
}

grpc::Status FixturesService::UpdateFixture(grpc::ServerContext* context,
                                            const v1::UpdateFixtureRequest* request,
                                            grpc::ServerWriter<v1::FixtureEvent>* writer) {
  Call call(context, "UpdateFixture", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  struct State {
    fixture::AprioriModel model;
    UpdateFixtureInput in;
    fixture::FixtureVersion version;
  };
  auto st = std::make_shared<State>();
  const std::string name = request->name();
  try {
    st->in = read_request(*request, limits_);
    st->model = store_.model(name);
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  auto work = [this, st, name](Job& job) {
    fixture::UpdateOptions o;
    o.wide_beta_mm = wide_field_mm_;
    // The latest version when the job starts: a batch queued behind another warms from its
    // result; the exploration's final update tries it beside its cold start.
    const std::optional<fixture::WarmStart> warm = warm_start(name);
    bool warm_run = false;  // the run under way starts from `warm`
    o.dreg.progress = [&job, &warm_run](registration::IterationInfo i) {
      if (warm_run && i.stage == "rigid") i.stage = "rigid, warm";  // from the last batch's pose
      job.report(i);
      return !job.cancelled();
    };
    if (st->in.provisional) {
      warm_run = warm.has_value();
      st->version = fixture::update_provisional(st->model, st->in.scan, 0, o, warm);
    } else {
      st->version = fixture::update_fixture(st->model, st->in.scan, 0, o);
      // After an exploration's batches, the final update from their pose too, and the better of
      // the two (fixture::warm_is_better, logged): either start alone lost on some exploration
      // (issue 29).
      if (warm && !job.cancelled()) {
        warm_run = true;
        fixture::FixtureVersion from_warm =
            fixture::update_fixture(st->model, st->in.scan, 0, fixture::final_options(o, warm));
        const api::FitCheck cold = st->version.fit_check, hot = from_warm.fit_check;
        const bool kept_warm = fixture::warm_is_better(cold, hot);
        if (kept_warm) st->version = std::move(from_warm);
        spdlog::info("final update of '{}' after batches: kept the {} start (cold: {}, inliers {:.3f}, "
                     "residual {:.3f} mm; warm: {}, inliers {:.3f}, residual {:.3f} mm)",
                     name, kept_warm ? "warm" : "cold", api::to_string(cold.verdict),
                     cold.inlier_fraction, cold.residual_mm, api::to_string(hot.verdict),
                     hot.inlier_fraction, hot.residual_mm);
      }
    }
    if (!job.commit()) return;  // from here the call answers OK: watchers get this version
    // Stored whole, so that GetFixture and WatchFixture give the version streamed here.
    st->version.stats.seconds_queued = job.seconds_queued();
    st->version.version = store_.add_version(name, st->version);
    remember(name, st->version);
    changed();
  };
  std::function<void(const std::shared_ptr<Job>&)> queued;
  if (st->in.provisional)
    queued = [this, name](const std::shared_ptr<Job>& job) { supersede(name, job); };
  const grpc::Status status =
      run_streamed(scheduler_, context, writer, call, work,
                   {.plain = "",
                    .field_beta_mm = fixture::UpdateOptions{}.dreg.beta_mm,
                    .wide_beta_mm = wide_field_mm_,
                    .bend_beta_mm = fixture::UpdateOptions{}.dreg.bend_beta_mm},
                   nullptr, queued);
  if (!status.ok()) return call.finish(status);
  v1::FixtureEvent event;
  wire::to_proto(name, st->version, event.mutable_version());
  call.sent(event.ByteSizeLong());
  writer->Write(event);
  return call.finish(grpc::Status::OK);
}

grpc::Status FixturesService::GetFixture(grpc::ServerContext* context,
                                         const v1::GetFixtureRequest* request,
                                         v1::FixtureVersion* response) {
  Call call(context, "GetFixture", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  try {
    require_name(request->name());
    if (request->version() < 0) throw wire::WireError("version: must be >= 0 (0: the latest)");
    wire::to_proto(request->name(), store_.version(request->name(), request->version()), response);
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
  call.sent(response->ByteSizeLong());
  return call.finish(grpc::Status::OK);
}

grpc::Status FixturesService::WatchFixture(grpc::ServerContext* context,
                                           const v1::WatchFixtureRequest* request,
                                           grpc::ServerWriter<v1::FixtureVersion>* writer) {
  Call call(context, "WatchFixture", security_, request->ByteSizeLong());
  if (auto s = call.authorize(); !s.ok()) return call.finish(s);
  const std::string& name = request->name();
  int last = request->after_version();
  ++watchers_;
  struct Leave {
    std::atomic<int>& n;
    ~Leave() { --n; }
  } leave{watchers_};
  try {
    require_name(name);
    if (last < 0) throw wire::WireError("after_version: must be >= 0");
    for (;;) {
      long long generation;
      {
        std::lock_guard lock(watch_mutex_);
        if (stopping_)
          return call.finish({grpc::StatusCode::UNAVAILABLE, "the server is shutting down"});
        generation = generation_;
      }
      if (context->IsCancelled()) return call.finish({grpc::StatusCode::CANCELLED, "client left"});
      const int latest = store_.latest_version(name);  // NOT_FOUND once the model is deleted
      for (int v = last + 1; v <= latest; ++v) {
        v1::FixtureVersion m;
        wire::to_proto(name, store_.version(name, v), &m);
        call.sent(m.ByteSizeLong());
        if (!writer->Write(m)) return call.finish({grpc::StatusCode::CANCELLED, "client left"});
        last = v;
      }
      // Wake on a change, on shutdown, or every second to notice a client that has left.
      std::unique_lock lock(watch_mutex_);
      watch_cv_.wait_for(lock, std::chrono::seconds(1),
                         [&] { return stopping_ || generation_ != generation; });
    }
  } catch (...) {
    return call.finish(status_of(std::current_exception()));
  }
}

}  // namespace vfreg::service
