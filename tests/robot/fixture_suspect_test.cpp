// A version whose fit check is suspect (the data do not pin the registration, issue 33) is not
// rendered: vfreg-robot against a scripted gRPC Fixtures service on loopback. The version in force
// stays (at the start, the a-priori model), the suspect one is counted, logged once and named in
// the report with its reason; an ok or unchecked version after it swaps in as before; a verdict
// this build does not know makes the version undecodable (refused).

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>
#include <vector>

#include "support/command.hpp"
#include "support/files.hpp"
#include "vfreg/geometry/primitives.hpp"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::robot {
namespace {

namespace fs = std::filesystem;

// A flat 60 mm square with a three-sample curve across it.
void flat_fixture(v1::Mesh* mesh, v1::Curve* curve) {
  geometry::HeightFieldOptions o;
  o.size_x = o.size_y = 60.0;
  o.cells_x = o.cells_y = 6;
  wire::to_proto(geometry::make_height_field([](double, double) { return 0.0; }, o), mesh);
  geometry::Points c(3, 3);
  c << -20, 0, 0, 0, 0, 0, 20, 0, 0;
  wire::to_proto(c, curve);
}

v1::FixtureVersion version(int n, v1::FitVerdict verdict, const std::string& reason = "") {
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

// GetFixture: `start`, or NOT_FOUND without one. GetModel: the flat a-priori model. WatchFixture:
// `watch` (those after the request's version), then `update` once UpdateFixture has answered it,
// then open until the client leaves. UpdateFixture: `update` at once.
struct Script {
  std::optional<v1::FixtureVersion> start;
  std::vector<v1::FixtureVersion> watch;
  std::optional<v1::FixtureVersion> update;
};

class ScriptedFixtures final : public v1::Fixtures::Service {
 public:
  explicit ScriptedFixtures(Script s) : s_(std::move(s)) {}
  std::atomic<int> watch_after{-1}, updates{0}, models{0};

  grpc::Status GetModel(grpc::ServerContext*, const v1::GetModelRequest*, v1::Model* out) override {
    ++models;
    flat_fixture(out->mutable_mesh(), out->mutable_curve());
    return grpc::Status::OK;
  }
  grpc::Status GetFixture(grpc::ServerContext*, const v1::GetFixtureRequest*,
                          v1::FixtureVersion* out) override {
    if (!s_.start) return grpc::Status(grpc::StatusCode::NOT_FOUND, "no version yet");
    *out = *s_.start;
    return grpc::Status::OK;
  }
  grpc::Status UpdateFixture(grpc::ServerContext*, const v1::UpdateFixtureRequest*,
                             grpc::ServerWriter<v1::FixtureEvent>* w) override {
    if (!s_.update) return grpc::Status(grpc::StatusCode::UNIMPLEMENTED, "no update scripted");
    v1::FixtureEvent e;
    *e.mutable_version() = *s_.update;
    w->Write(e);
    ++updates;
    return grpc::Status::OK;
  }
  grpc::Status WatchFixture(grpc::ServerContext* ctx, const v1::WatchFixtureRequest* req,
                            grpc::ServerWriter<v1::FixtureVersion>* w) override {
    watch_after = req->after_version();
    for (const v1::FixtureVersion& v : s_.watch)
      if (v.version() > req->after_version()) w->Write(v);
    bool sent_update = false;
    while (!ctx->IsCancelled()) {
      if (!sent_update && s_.update && updates.load() > 0 &&
          s_.update->version() > req->after_version()) {
        w->Write(*s_.update);  // as the real server's watch brings the new version too
        sent_update = true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return grpc::Status::OK;
  }

 private:
  Script s_;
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

bool has(const std::string& out, const std::string& what) {
  return out.find(what) != std::string::npos;
}

// `hold` on the wall clock for 3 s: the scripted versions all arrive within the first few ms of
// the watch, so their outcome does not depend on the machine's pace.
struct HoldRun {
  std::string out;
  int code = -1;
  nlohmann::json stats, report;
};

HoldRun hold(const ScriptedServer& s, const std::string& name) {
  const fs::path d = vfreg::testing::temp_dir("robot", name);
  HoldRun r;
  r.out = vfreg::testing::run_command(
      std::string(VFREG_ROBOT) + " --scenario hold --duration-s 3 --no-realtime --server " +
          s.target() + " --model m --stats " + (d / "stats.json").string() + " --report " +
          (d / "report.json").string(),
      &r.code);
  if (r.code == 0) {
    r.stats = vfreg::testing::read_json(d / "stats.json");
    r.report = vfreg::testing::read_json(d / "report.json");
  }
  fs::remove_all(d);
  return r;
}

TEST(FixtureRefusal, ASuspectVersionIsNotRenderedAndTheNextGoodOneSwapsIn) {
  const std::string why = "a distinct pose explains the scan nearly as well (gap 0.01)";
  Script script;
  script.start = version(1, v1::FIT_OK);
  script.watch = {version(2, v1::FIT_SUSPECT, why),
                  version(3, static_cast<v1::FitVerdict>(7)),  // a verdict this build lacks
                  version(4, v1::FIT_OK), version(5, v1::FIT_UNCHECKED)};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const HoldRun r = hold(fake, "fixture_suspect_watch");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.stats["fixtures_suspect"].get<int>(), 1) << r.out;
  EXPECT_EQ(r.stats["fixtures_refused"].get<int>(), 1) << r.out;  // version 3
  EXPECT_EQ(r.stats["fixture_swaps"].get<int>(), 3) << r.out;     // versions 1, 4 and 5
  EXPECT_TRUE(has(r.out, "fixture version 2 of 'm' is suspect (" + why +
                             "): not rendered; version 1 stays in force"))
      << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 3 of 'm' refused")) << r.out;
  EXPECT_TRUE(has(r.out, "fit_check.verdict: 7")) << r.out;  // the refusal names the field
  EXPECT_FALSE(has(r.out, "fixture version 2 of 'm' swapped in")) << r.out;
  EXPECT_FALSE(has(r.out, "fixture version 3 of 'm' swapped in")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 4 of 'm' swapped in")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 5 of 'm' swapped in")) << r.out;  // unchecked: as ever
  EXPECT_EQ(r.report["fixture"]["version_in_force"].get<int>(), 5) << r.report.dump();
  ASSERT_EQ(r.report["fixture"]["suspect"].size(), 1u) << r.report.dump();
  EXPECT_EQ(r.report["fixture"]["suspect"][0]["version"].get<int>(), 2);
  EXPECT_EQ(r.report["fixture"]["suspect"][0]["reason"], why);
  EXPECT_EQ(r.report["fixture"]["refused"].get<int>(), 1);
  EXPECT_EQ(r.stats["fault"]["reason"], "none");
}

// No version fit to render at the start: the a-priori model (version 0) instead, and the watch
// goes on after the suspect version.
TEST(FixtureRefusal, ASuspectStartingVersionLeavesTheAPrioriModelInForce) {
  Script script;
  script.start = version(3, v1::FIT_SUSPECT, "explains 40% of the scan");
  script.watch = {version(4, v1::FIT_OK)};
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const HoldRun r = hold(fake, "fixture_suspect_start");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(fake.service.models.load(), 1);
  EXPECT_EQ(fake.service.watch_after.load(), 3);
  EXPECT_TRUE(has(r.out,
                  "fixture version 3 of 'm' is suspect (explains 40% of the scan): not "
                  "rendered; no version is in force yet"))
      << r.out;
  EXPECT_TRUE(has(r.out, "starting on the a-priori model (version 0)")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 0 of 'm' swapped in")) << r.out;
  EXPECT_TRUE(has(r.out, "fixture version 4 of 'm' swapped in")) << r.out;
  EXPECT_EQ(r.stats["fixtures_suspect"].get<int>(), 1) << r.out;
  EXPECT_EQ(r.stats["fixtures_refused"].get<int>(), 0) << r.out;
  EXPECT_EQ(r.stats["fixture_swaps"].get<int>(), 2) << r.out;  // version 0, then version 4
  EXPECT_EQ(r.report["fixture"]["version_in_force"].get<int>(), 4);
  EXPECT_EQ(r.report["fixture"]["suspect"][0]["version"].get<int>(), 3) << r.report.dump();
}

// `full` whose update comes back suspect (and is brought by the watch as well): the run ends on
// its own at once (exit 1, as for an update refused by the fixture check: nothing was traced),
// the report says "suspect" and names version 1 with its reason, version 0 stays in force and
// the version is counted once. The simulated clock: loop time stands still while the server is
// awaited.
TEST(FixtureRefusal, AFullRunWhoseUpdateIsSuspectEndsOnThePreviousVersion) {
  const std::string why = "residual 2.4 mm against the scan's roughness 0.3 mm";
  Script script;  // no version yet: the a-priori model
  script.update = version(1, v1::FIT_SUSPECT, why);
  ScriptedServer fake(std::move(script));
  ASSERT_GT(fake.port, 0);
  const fs::path d = vfreg::testing::temp_dir("robot", "fixture_suspect_full");
  int code = 0;
  const std::string out = vfreg::testing::run_command(
      std::string(VFREG_ROBOT) +
          " --clock sim --slave stage --scenario full --scan-region 10,10,30,20 --scan-spacing 5"
          " --no-realtime --server " +
          fake.target() + " --model m --stats " + (d / "stats.json").string() + " --report " +
          (d / "report.json").string(),
      &code);
  EXPECT_EQ(code, 1) << out;
  EXPECT_EQ(fake.service.updates.load(), 1) << out;
  const nlohmann::json r = vfreg::testing::read_json(d / "report.json");
  const nlohmann::json s = vfreg::testing::read_json(d / "stats.json");
  EXPECT_EQ(r["full"]["update"], "suspect") << r.dump();
  EXPECT_EQ(r["full"]["uploaded_version"].get<int>(), 1);
  EXPECT_EQ(r["full"]["fixture_versions_seen"].get<int>(), 0);
  EXPECT_FALSE(r.contains("trace"));
  EXPECT_EQ(r["fixture"]["version_in_force"].get<int>(), 0) << r.dump();
  ASSERT_EQ(r["fixture"]["suspect"].size(), 1u) << r.dump();
  EXPECT_EQ(r["fixture"]["suspect"][0]["version"].get<int>(), 1);
  EXPECT_EQ(r["fixture"]["suspect"][0]["reason"], why);
  EXPECT_EQ(r["safe_stop"]["reason"], "end") << r.dump();
  EXPECT_EQ(r["fault"], "none");
  EXPECT_EQ(s["fixtures_suspect"].get<int>(), 1) << out;
  EXPECT_EQ(s["fixture_swaps"].get<int>(), 1) << out;  // the a-priori model only
  EXPECT_TRUE(has(out, "UpdateFixture: version 1 is suspect; not traced; version 0 stays in force"))
      << out;
  fs::remove_all(d);
}

}  // namespace
}  // namespace vfreg::robot
