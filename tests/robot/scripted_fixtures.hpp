#pragma once
// A scripted gRPC Fixtures service on loopback, for vfreg-robot's server link (in process or the
// whole process): stored versions, a watch stream and update answers, all fixed up front.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "vfreg/geometry/primitives.hpp"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::robot::testing {

// A flat 60 mm square with a three-sample curve across it.
inline void flat_fixture(v1::Mesh* mesh, v1::Curve* curve) {
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = 60.0;
  o.cells_x = o.cells_y = 6;
  wire::to_proto(geometry::make_height_field([](double, double) { return 0.0; }, o), mesh);
  geometry::Points c(3, 3);
  c << -20, 0, 0, 0, 0, 0, 20, 0, 0;
  wire::to_proto(c, curve);
}

inline v1::FixtureVersion version(int n, v1::FitVerdict verdict, const std::string& reason = "") {
  v1::FixtureVersion v;
  v.set_name("m");
  v.set_version(n);
  flat_fixture(v.mutable_mesh(), v.mutable_curve());
  if (verdict != v1::FIT_UNCHECKED) {  // unset: an older server's version
    v.mutable_fit_check()->set_verdict(verdict);
    v.mutable_fit_check()->set_reason(reason);
  }
  return v;
}

inline constexpr auto kUnknownVerdict = static_cast<v1::FitVerdict>(7);  // one this build lacks

// GetFixture: the one of `stored` asked for, version 0 the last (the latest); NOT_FOUND for one
// not there. GetModel: the flat a-priori model. UpdateFixture: the next of `updates` (none left,
// or nullopt: INVALID_ARGUMENT), each call first waiting while `hold_updates` is set.
// WatchFixture: `watch` (those after the request's version), then each update answered so far,
// then open until the client leaves.
struct Script {
  std::vector<v1::FixtureVersion> stored;
  std::vector<v1::FixtureVersion> watch;
  std::vector<std::optional<v1::FixtureVersion>> updates;
};

class ScriptedFixtures final : public v1::Fixtures::Service {
 public:
  explicit ScriptedFixtures(Script s) : s_(std::move(s)) {}
  std::atomic<int> watch_after{-1}, updates{0}, models{0};
  std::atomic<bool> hold_updates{false};
  std::atomic<int> updates_called{0};  // reached the handler (before the hold)

  std::vector<int> asked() const {  // the versions GetFixture was asked for, in order
    std::lock_guard<std::mutex> lock(mutex_);
    return asked_;
  }

  grpc::Status GetModel(grpc::ServerContext*, const v1::GetModelRequest*, v1::Model* out) override {
    ++models;
    flat_fixture(out->mutable_mesh(), out->mutable_curve());
    return grpc::Status::OK;
  }
  grpc::Status GetFixture(grpc::ServerContext*, const v1::GetFixtureRequest* req,
                          v1::FixtureVersion* out) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      asked_.push_back(req->version());
    }
    for (auto v = s_.stored.rbegin(); v != s_.stored.rend(); ++v)
      if (req->version() == 0 || v->version() == req->version()) {
        *out = *v;
        return grpc::Status::OK;
      }
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "no such version");
  }
  grpc::Status UpdateFixture(grpc::ServerContext* ctx, const v1::UpdateFixtureRequest*,
                             grpc::ServerWriter<v1::FixtureEvent>* w) override {
    const int n = updates_called++;
    while (hold_updates.load() && !ctx->IsCancelled())
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (n >= static_cast<int>(s_.updates.size()) || !s_.updates[n]) {
      ++updates;
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "scan: scripted refusal");
    }
    v1::FixtureEvent e;
    *e.mutable_version() = *s_.updates[n];
    w->Write(e);
    ++updates;
    return grpc::Status::OK;
  }
  grpc::Status WatchFixture(grpc::ServerContext* ctx, const v1::WatchFixtureRequest* req,
                            grpc::ServerWriter<v1::FixtureVersion>* w) override {
    watch_after = req->after_version();
    for (const v1::FixtureVersion& v : s_.watch)
      if (v.version() > req->after_version()) w->Write(v);
    std::size_t sent = 0;  // of the updates, as the real server's watch brings them too
    while (!ctx->IsCancelled()) {
      const std::size_t answered = std::min<std::size_t>(updates.load(), s_.updates.size());
      for (; sent < answered; ++sent)
        if (s_.updates[sent] && s_.updates[sent]->version() > req->after_version())
          w->Write(*s_.updates[sent]);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return grpc::Status::OK;
  }

 private:
  Script s_;
  mutable std::mutex mutex_;
  std::vector<int> asked_;
};

struct ScriptedServer {
  ScriptedFixtures service;
  int port = 0;
  std::unique_ptr<grpc::Server> server;
  explicit ScriptedServer(Script s) : service(std::move(s)) {
    grpc::EnableDefaultHealthCheckService(true);
    grpc::ServerBuilder b;
    b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
    b.RegisterService(&service);
    server = b.BuildAndStart();
  }
  ~ScriptedServer() {
    server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
  }
  std::string target() const { return "127.0.0.1:" + std::to_string(port); }
};

}  // namespace vfreg::robot::testing
