// The model-store contract, run on both implementations: the data dir and PostgreSQL (a real
// server from Debian's package, the ctest fixture `postgres`; each test in a database of its own).
// Then what only the shared store has: replicas that see each other's writes and announce them,
// migrations, hostile rows, and a database that goes away under it.

#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "support/eventually.hpp"
#include "support/postgres.hpp"
#include "support/small_phantom.hpp"
#include "test_server.hpp"
#include "vfreg/fixture/directory_store.hpp"
#include "vfreg/service/engine_wire.hpp"
#include "vfreg/service/postgres_store.hpp"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/wire/convert.hpp"

namespace vfreg::service {
namespace {

namespace fs = std::filesystem;
using fixture::FixtureVersion;
using fixture::StoreError;
using vfreg::testing::eventually;

const fixture::AprioriModel& small_model() {
  static const fixture::AprioriModel m = [] {
    const phantom::Phantom ph = phantom::make_phantom(vfreg::testing::small_phantom_options());
    // No laser scan, so no registration: the store is under test, and TBB's parallel E-step
    // would only give the thread sanitizer races it cannot see through.
    fixture::ModelOptions o;
    static_cast<api::ModelOptions&>(o) = vfreg::testing::small_model_options();
    return fixture::build_model(ph.model, ph.curve_model, nullptr, o);
  }();
  return m;
}

// A version of the small model, told apart by `tag` (its curve moved by tag mm).
FixtureVersion version_tagged(double tag) {
  const auto& m = small_model();
  FixtureVersion v;
  v.mesh = m.mesh;
  v.points = m.points;
  v.curve = m.curve;
  v.curve.col(0).array() += tag;
  v.correspondences.index = Eigen::VectorXi::LinSpaced(7, 0, 6);
  v.correspondences.posterior = Eigen::VectorXd::LinSpaced(7, 0.1, 0.7);
  v.correspondences.reverse = Eigen::VectorXi::LinSpaced(5, 6, 2);
  v.curve_confidence_mm = Eigen::VectorXd::LinSpaced(v.curve.rows(), 0.1, 3.0 + tag);
  v.vertex_confidence_mm = Eigen::VectorXd::LinSpaced(v.mesh.vertex_count(), 0.2, 1.0);
  v.stats.iterations = 17;
  v.stats.sigma2 = 0.125;
  v.stats.solver = "low-rank";
  // Every field, with doubles that no short decimal holds.
  v.stats.truncated_iterations = 5;
  v.stats.objective = -1.0 / 3.0;
  v.stats.seconds_setup = 1e-7 / 3.0;
  v.stats.seconds_estep = 0.1 + 0.2;
  v.stats.seconds_mstep = 2.0 / 7.0;
  v.stats.seconds_total = 1.2345678901234567;
  v.stats.seconds_queued = 4.9e-324;  // the smallest denormal
  v.stats.pairs = (1LL << 53) + 12345;
  v.stats.rank = 96;
  v.stats.termination = registration::Termination::converged;
  v.options.dreg.beta_mm = 40.0;
  v.options.dreg.lambda = 3.0;
  v.options.dreg.bend_beta_mm = 200.0;
  return v;
}

double tag_of(const FixtureVersion& v) {
  return v.curve(0, 0) - small_model().curve(0, 0);
}

// Opens a store, and a second one on the same place (a restart, or another replica).
class Contract : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql") {
      const fs::path pg = vfreg::testing::shared_postgres_dir();
      if (pg.empty()) GTEST_SKIP() << "not under the ctest fixture `postgres`";
      uri_ = vfreg::testing::fresh_database(pg, "contract");
    } else {
      dir_ = testing::fresh_dir("contract");
    }
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  std::unique_ptr<fixture::ModelStore> open() const {
    if (!uri_.empty()) return std::make_unique<PostgresStore>(uri_);
    return std::make_unique<fixture::DirectoryStore>(dir_);
  }
  // Rewrites the record of model m's `version` behind the store's back: `edit` on the data
  // dir's version.json, `record_sql` (an expression of `record`, jsonb) in PostgreSQL.
  void tamper(int version, const std::function<void(nlohmann::json&)>& edit,
              const std::string& record_sql) const {
    if (!uri_.empty()) {
      vfreg::testing::psql(uri_, "UPDATE fixture_versions SET record = " + record_sql +
                                     " WHERE model = 'm' AND version = " + std::to_string(version));
      return;
    }
    for (const auto& d : fs::directory_iterator(dir_ / "models" / "m" / "versions")) {
      const fs::path file = d.path() / "version.json";
      nlohmann::json j = nlohmann::json::parse(std::ifstream(file));
      if (j.at("version") != version) continue;
      edit(j);
      std::ofstream(file) << j.dump();
      return;
    }
    FAIL() << "no version " << version;
  }
  std::string uri_;
  fs::path dir_;
};

TEST_P(Contract, ModelsRoundTripExactlyAndASecondStoreSeesThem) {
  const auto store = open();
  const auto& m = small_model();
  store->create("liver-1", m);
  const auto other = open();
  for (const auto* s : {store.get(), other.get()}) {
    const fixture::AprioriModel back = s->model("liver-1");
    EXPECT_EQ(back.points.points, m.points.points);
    EXPECT_EQ(back.points.normals, m.points.normals);
    EXPECT_EQ(back.mesh.vertices, m.mesh.vertices);
    EXPECT_EQ(back.mesh.faces, m.mesh.faces);
    EXPECT_EQ(back.curve, m.curve);
    EXPECT_EQ(back.curve_digitized, m.curve_digitized);
    EXPECT_EQ(back.curve_fit.control_points(), m.curve_fit.control_points());
    EXPECT_DOUBLE_EQ(back.curve_fit_rms, m.curve_fit_rms);
    const fixture::ModelInfo i = s->info("liver-1");
    EXPECT_EQ(i.points, static_cast<std::size_t>(m.points.size()));
    EXPECT_EQ(i.curve_points, static_cast<std::size_t>(m.curve.rows()));
    EXPECT_EQ(i.versions, 0);
  }
  store->create("a-first", m);
  const auto models = other->list();
  ASSERT_EQ(models.size(), 2u);
  EXPECT_EQ(models[0].name, "a-first");  // by name
  EXPECT_EQ(models[1].name, "liver-1");
}

TEST_P(Contract, VersionsAreNumberedAndKeepEverything) {
  const auto store = open();
  store->create("m", small_model());
  EXPECT_EQ(store->latest_version("m"), 0);
  const FixtureVersion v1 = version_tagged(1.0), v2 = version_tagged(2.0);
  EXPECT_EQ(store->add_version("m", v1), 1);
  EXPECT_EQ(store->add_version("m", v2), 2);
  EXPECT_EQ(store->latest_version("m"), 2);
  EXPECT_EQ(store->info("m").versions, 2);
  const auto other = open();
  EXPECT_EQ(other->version("m").version, 2);  // 0: the latest
  const FixtureVersion back = other->version("m", 1);
  EXPECT_EQ(back.version, 1);
  EXPECT_EQ(back.curve, v1.curve);
  EXPECT_EQ(back.mesh.vertices, v1.mesh.vertices);
  EXPECT_EQ(back.mesh.faces, v1.mesh.faces);
  EXPECT_EQ(back.points.points, v1.points.points);
  EXPECT_EQ(back.correspondences.index, v1.correspondences.index);
  EXPECT_EQ(back.correspondences.posterior, v1.correspondences.posterior);
  EXPECT_EQ(back.curve_confidence_mm, v1.curve_confidence_mm);
  EXPECT_EQ(back.vertex_confidence_mm, v1.vertex_confidence_mm);
  EXPECT_EQ(back.stats.iterations, 17);
  EXPECT_EQ(back.stats.sigma2, 0.125);
  EXPECT_EQ(back.stats.solver, "low-rank");
  EXPECT_EQ(back.options.dreg.beta_mm, 40.0);
  EXPECT_EQ(back.options.dreg.lambda, 3.0);
  EXPECT_EQ(back.options.dreg.bend_beta_mm, 200.0);
  EXPECT_EQ(other->version("m", 2).curve, v2.curve);
  // What the wire carries of it, byte for byte: every stat, every match both ways.
  FixtureVersion numbered = v1;
  numbered.version = 1;
  ::vfreg::v1::FixtureVersion stored, made;
  wire::to_proto("m", back, &stored);
  wire::to_proto("m", numbered, &made);
  EXPECT_EQ(stored.SerializeAsString(), made.SerializeAsString())
      << stored.stats().DebugString() << " against " << made.stats().DebugString();
  EXPECT_EQ(stored.correspondences().reverse_size(), 5);
  EXPECT_EQ(stored.stats().termination(), "converged");
}

TEST_P(Contract, NonFiniteStatsReadBackByteForByte) {
  const auto store = open();
  store->create("m", small_model());
  FixtureVersion v = version_tagged(1.0);
  v.stats.objective = std::numeric_limits<double>::infinity();
  v.stats.sigma2 = -std::numeric_limits<double>::infinity();
  v.stats.seconds_setup = std::numeric_limits<double>::quiet_NaN();
  v.version = store->add_version("m", v);
  const FixtureVersion back = open()->version("m", 1);
  EXPECT_EQ(back.stats.objective, std::numeric_limits<double>::infinity());
  EXPECT_EQ(back.stats.sigma2, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(back.stats.seconds_setup));
  ::vfreg::v1::FixtureVersion stored, made;
  wire::to_proto("m", back, &stored);
  wire::to_proto("m", v, &made);
  EXPECT_EQ(stored.stats().SerializeAsString(), made.stats().SerializeAsString())
      << stored.stats().DebugString() << " against " << made.stats().DebugString();
}

// An ok check with no distinct runner-up and a suspect one with a runner-up and non-finite
// numbers, read back byte for byte; a version stored before the check reads unchecked, and a
// verdict no build knows is corrupt.
TEST_P(Contract, FitChecksReadBackByteForByteAndOlderVersionsAreUnchecked) {
  const auto store = open();
  store->create("m", small_model());
  FixtureVersion ok = version_tagged(1.0), suspect = version_tagged(2.0);
  ok.fit_check.verdict = api::FitVerdict::ok;
  ok.fit_check.residual_mm = 0.1 + 0.02;  // no short decimal holds these
  ok.fit_check.inlier_fraction = 49.0 / 50.0;
  ok.fit_check.roughness_mm = 1.0 / 30.0;
  suspect.fit_check.verdict = api::FitVerdict::suspect;
  suspect.fit_check.residual_mm = std::numeric_limits<double>::infinity();
  suspect.fit_check.inlier_fraction = 0.25;
  suspect.fit_check.runner_up = {0.004, 6.1};
  suspect.fit_check.reason = "a pose 6.1 mm away explains the scan as well (a flat patch slides)";
  ok.version = store->add_version("m", ok);
  suspect.version = store->add_version("m", suspect);
  const auto other = open();
  const FixtureVersion ok_back = other->version("m", 1), suspect_back = other->version("m", 2);
  EXPECT_EQ(ok_back.fit_check.verdict, api::FitVerdict::ok);
  EXPECT_EQ(ok_back.fit_check.residual_mm, 0.1 + 0.02);
  EXPECT_FALSE(ok_back.fit_check.runner_up.exists());
  EXPECT_TRUE(std::isnan(ok_back.fit_check.runner_up.curve_shift_mm));
  EXPECT_EQ(suspect_back.fit_check.verdict, api::FitVerdict::suspect);
  EXPECT_EQ(suspect_back.fit_check.residual_mm, std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(suspect_back.fit_check.roughness_mm));
  EXPECT_EQ(suspect_back.fit_check.runner_up.score_gap, 0.004);
  EXPECT_EQ(suspect_back.fit_check.runner_up.curve_shift_mm, 6.1);
  EXPECT_EQ(suspect_back.fit_check.reason, suspect.fit_check.reason);
  for (const FixtureVersion* v : {&ok, &suspect}) {
    ::vfreg::v1::FitCheck stored, made;
    wire::to_proto(other->version("m", v->version).fit_check, &stored);
    wire::to_proto(v->fit_check, &made);
    EXPECT_EQ(stored.SerializeAsString(), made.SerializeAsString())
        << stored.DebugString() << " against " << made.DebugString();
  }
  // Stored before there was a check: unchecked, every number NaN.
  tamper(
      1, [](nlohmann::json& j) { j.erase("fit_check"); }, "record - 'fit_check'");
  const api::FitCheck old = other->version("m", 1).fit_check;
  EXPECT_EQ(old.verdict, api::FitVerdict::unchecked);
  EXPECT_TRUE(std::isnan(old.residual_mm));
  EXPECT_FALSE(old.runner_up.exists());
  EXPECT_TRUE(old.reason.empty());
  EXPECT_EQ(other->version("m", 1).curve, ok.curve);  // the rest as it was
  tamper(
      2, [](nlohmann::json& j) { j["fit_check"]["verdict"] = "probably"; },
      "jsonb_set(record, '{fit_check,verdict}', '\"probably\"')");
  try {
    other->version("m", 2);
    FAIL() << "read a verdict that is none";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreError::Kind::corrupt);
    EXPECT_NE(std::string(e.what()).find("fit_check.verdict: 'probably' is no verdict"),
              std::string::npos)
        << e.what();
  }
}

// A batch's version keeps its mark on either store; one stored before there were batches (no
// field) is final, and a mark that is no boolean is corrupt.
TEST_P(Contract, ProvisionalVersionsKeepTheirMarkAndOlderOnesAreFinal) {
  const auto store = open();
  store->create("m", small_model());
  FixtureVersion batch = version_tagged(1.0), final_version = version_tagged(2.0);
  batch.provisional = true;
  store->add_version("m", batch);
  store->add_version("m", final_version);
  const auto other = open();
  EXPECT_TRUE(other->version("m", 1).provisional);
  EXPECT_FALSE(other->version("m", 2).provisional);
  EXPECT_FALSE(other->version("m").provisional);
  ::vfreg::v1::FixtureVersion stored;
  wire::to_proto("m", other->version("m", 1), &stored);
  EXPECT_TRUE(stored.provisional());
  tamper(
      1, [](nlohmann::json& j) { j.erase("provisional"); }, "record - 'provisional'");
  EXPECT_FALSE(other->version("m", 1).provisional);
  EXPECT_EQ(other->version("m", 1).curve, batch.curve);  // the rest as it was
  tamper(
      2, [](nlohmann::json& j) { j["provisional"] = "perhaps"; },
      "jsonb_set(record, '{provisional}', '\"perhaps\"')");
  try {
    other->version("m", 2);
    FAIL() << "read a mark that is no boolean";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreError::Kind::corrupt);
    EXPECT_NE(std::string(e.what()).find("provisional: \"perhaps\" is no boolean"),
              std::string::npos)
        << e.what();
  }
}

StoreError::Kind kind_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const StoreError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no StoreError";
  return StoreError::Kind::io;
}

TEST_P(Contract, MistakesAreNamedAndChangeNothing) {
  const auto store = open();
  const auto& m = small_model();
  using K = StoreError::Kind;
  for (const char* bad : {"", "../etc", ".hidden", "a/b", "x y", "m'; DROP TABLE models; --"}) {
    EXPECT_EQ(kind_of([&] { store->create(bad, m); }), K::invalid_name) << bad;
    EXPECT_EQ(kind_of([&] { store->version(bad); }), K::invalid_name) << bad;
  }
  EXPECT_EQ(kind_of([&] { store->model("nope"); }), K::not_found);
  EXPECT_EQ(kind_of([&] { store->info("nope"); }), K::not_found);
  EXPECT_EQ(kind_of([&] { store->remove("nope"); }), K::not_found);
  EXPECT_EQ(kind_of([&] { store->latest_version("nope"); }), K::not_found);
  EXPECT_EQ(kind_of([&] { store->add_version("nope", version_tagged(0)); }), K::not_found);
  EXPECT_EQ(kind_of([&] { store->version("nope"); }), K::not_found);
  store->create("m", m);
  EXPECT_EQ(kind_of([&] { store->create("m", m); }), K::exists);
  EXPECT_EQ(kind_of([&] { store->version("m"); }), K::not_found);  // none yet
  store->add_version("m", version_tagged(1));
  EXPECT_EQ(kind_of([&] { store->version("m", 2); }), K::not_found);
  EXPECT_EQ(store->list().size(), 1u);
  // Deleting a model takes its versions; a new one of the name starts again at 1.
  store->remove("m");
  EXPECT_TRUE(store->list().empty());
  EXPECT_EQ(kind_of([&] { store->version("m", 1); }), K::not_found);
  store->create("m", m);
  EXPECT_EQ(store->add_version("m", version_tagged(5)), 1);
  EXPECT_EQ(tag_of(store->version("m", 1)), 5.0);
}

TEST_P(Contract, ConcurrentWritersGetDistinctConsecutiveVersions) {
  // Two stores on one place: two replicas for PostgreSQL; for the data dir (one process owns it)
  // both writers share one store.
  const auto a = open();
  const auto b = uri_.empty() ? nullptr : open();
  a->create("m", small_model());
  constexpr int kWriters = 8;
  std::vector<int> got(kWriters, 0);
  std::vector<std::thread> writers;
  for (int w = 0; w < kWriters; ++w) {
    fixture::ModelStore& s = (w % 2 && b) ? *b : *a;
    writers.emplace_back([&, w] { got[w] = s.add_version("m", version_tagged(w)); });
  }
  for (auto& t : writers) t.join();
  EXPECT_EQ(std::set<int>(got.begin(), got.end()), (std::set<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(a->latest_version("m"), kWriters);
  for (int w = 0; w < kWriters; ++w)  // each number holds what its writer wrote
    EXPECT_EQ(tag_of(a->version("m", got[w])), static_cast<double>(w)) << w;
}

INSTANTIATE_TEST_SUITE_P(Stores, Contract, ::testing::Values("directory", "postgresql"),
                         [](const auto& info) { return info.param; });

// The version UpdateFixture streams is the one GetFixture and WatchFixture give, byte for byte,
// through a real server on either store.
class OneRecord : public Contract {};

TEST_P(OneRecord, GetFixtureAndWatchFixtureGiveTheStreamedVersionByteForByte) {
  testing::TestServer s([&](ServerConfig& c) { c.store = uri_; }, dir_);
  const phantom::Phantom ph = phantom::make_phantom(vfreg::testing::small_phantom_options());
  s.client().create_model("m", ph.model, ph.curve_digitized, &ph.laser_scan,
                          vfreg::testing::small_model_options());
  auto stub = ::vfreg::v1::Fixtures::NewStub(
      grpc::CreateChannel(s.target(), grpc::InsecureChannelCredentials()));
  ::vfreg::v1::UpdateFixtureRequest update;
  update.set_name("m");
  wire::to_proto(ph.exploration, update.mutable_scan());
  std::string streamed;
  {
    grpc::ClientContext context;
    auto reader = stub->UpdateFixture(&context, update);
    ::vfreg::v1::FixtureEvent e;
    while (reader->Read(&e))
      if (e.has_version()) streamed = e.version().SerializeAsString();
    ASSERT_TRUE(reader->Finish().ok());
  }
  ::vfreg::v1::FixtureVersion seen;
  ASSERT_TRUE(seen.ParseFromString(streamed));
  EXPECT_GT(seen.correspondences().reverse_size(), 0);  // L_corr both ways
  EXPECT_EQ(seen.correspondences().reverse_size(), ph.exploration.size());
  EXPECT_FALSE(seen.stats().termination().empty());
  EXPECT_GT(seen.stats().pairs(), 0);
  EXPECT_GT(seen.stats().seconds_estep(), 0.0);
  EXPECT_GT(seen.curve_confidence_mm_size(), 0);
  EXPECT_EQ(seen.fit_check().verdict(), ::vfreg::v1::FIT_OK) << seen.fit_check().DebugString();
  ::vfreg::v1::GetFixtureRequest get;
  get.set_name("m");
  for (int version : {0, 1}) {  // the latest, and by number
    get.set_version(version);
    grpc::ClientContext context;
    ::vfreg::v1::FixtureVersion got;
    ASSERT_TRUE(stub->GetFixture(&context, get, &got).ok());
    EXPECT_EQ(got.fit_check().SerializeAsString(), seen.fit_check().SerializeAsString())
        << got.fit_check().DebugString() << " against " << seen.fit_check().DebugString();
    EXPECT_EQ(got.SerializeAsString(), streamed) << "GetFixture version " << version;
  }
  // A second server on the same store (a restart, or another replica) gives it too.
  testing::TestServer again([&](ServerConfig& c) { c.store = uri_; }, dir_);
  auto other = ::vfreg::v1::Fixtures::NewStub(
      grpc::CreateChannel(again.target(), grpc::InsecureChannelCredentials()));
  grpc::ClientContext context;
  ::vfreg::v1::WatchFixtureRequest watch;
  watch.set_name("m");
  auto reader = other->WatchFixture(&context, watch);
  ::vfreg::v1::FixtureVersion watched;
  ASSERT_TRUE(reader->Read(&watched));
  EXPECT_EQ(watched.fit_check().SerializeAsString(), seen.fit_check().SerializeAsString());
  EXPECT_EQ(watched.SerializeAsString(), streamed);
  context.TryCancel();
  while (reader->Read(&watched)) {
  }
  reader->Finish();
}

INSTANTIATE_TEST_SUITE_P(Stores, OneRecord, ::testing::Values("directory", "postgresql"),
                         [](const auto& info) { return info.param; });

// What only the shared store has.
class Shared : public ::testing::Test {
 protected:
  void SetUp() override {
    pg_ = vfreg::testing::shared_postgres_dir();
    if (pg_.empty()) GTEST_SKIP() << "not under the ctest fixture `postgres`";
    uri_ = vfreg::testing::fresh_database(pg_, "shared");
  }
  fs::path pg_;
  std::string uri_;
};

TEST_F(Shared, AVersionMadeThroughOneReplicaIsAnnouncedToTheOther) {
  PostgresStore a(uri_), b(uri_);
  std::atomic<int> news{0};
  a.on_change([&] { ++news; });
  // Its listener's first news (the catch-up after connecting) is given before it says listening.
  ASSERT_TRUE(eventually([&] { return a.listening() && b.listening(); }));
  b.create("m", small_model());
  const int before = news.load();
  b.add_version("m", version_tagged(1));
  EXPECT_TRUE(eventually([&] { return news.load() > before; }, std::chrono::seconds(10)));
  EXPECT_EQ(a.latest_version("m"), 1);
  a.on_change(nullptr);  // after this returns, the callback never runs again
  const int after = news.load();
  b.add_version("m", version_tagged(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(news.load(), after);
}

TEST_F(Shared, TheSchemaIsMigratedOnceEvenByReplicasStartingTogether) {
  std::vector<std::thread> starts;
  std::atomic<int> fresh{0}, ok{0};
  for (int i = 0; i < 4; ++i)
    starts.emplace_back([&] {
      PostgresStore s(uri_);
      ++ok;
      if (s.schema_found() == 0) ++fresh;
    });
  for (auto& t : starts) t.join();
  EXPECT_EQ(ok.load(), 4);
  EXPECT_EQ(fresh.load(), 1);  // one of them made it; the others found it made
  EXPECT_EQ(PostgresStore(uri_).schema_found(), 1);
  // A database a newer server has migrated is refused, not misread.
  vfreg::testing::psql(uri_, "INSERT INTO schema_version (version) VALUES (99)");
  try {
    PostgresStore s(uri_);
    FAIL() << "opened a schema newer than it knows";
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreError::Kind::io);
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
  }
}

TEST_F(Shared, HostileRowsAreCorruptNotACrash) {
  PostgresStore s(uri_);
  s.create("good", small_model());
  s.create("bad-geometry", small_model());
  s.create("bad-record", small_model());
  s.add_version("good", version_tagged(1));
  vfreg::testing::psql(uri_,
                       "UPDATE models SET geometry = '\\xdeadbeef' WHERE name = 'bad-geometry'");
  vfreg::testing::psql(
      uri_, "UPDATE models SET record = '{\"points\": \"many\"}' WHERE name = 'bad-record'");
  vfreg::testing::psql(
      uri_, "UPDATE fixture_versions SET record = '{\"version\": 1}' WHERE model = 'good'");
  EXPECT_EQ(kind_of([&] { s.model("bad-geometry"); }), StoreError::Kind::corrupt);
  EXPECT_EQ(kind_of([&] { s.info("bad-record"); }), StoreError::Kind::corrupt);
  EXPECT_EQ(kind_of([&] { s.version("good", 1); }), StoreError::Kind::corrupt);
  std::vector<std::string> aside;
  const auto models = s.list(&aside);
  ASSERT_EQ(models.size(), 2u);  // bad-record skipped, said; nothing deleted from a shared store
  ASSERT_EQ(aside.size(), 1u);
  EXPECT_NE(aside[0].find("bad-record"), std::string::npos) << aside[0];
  EXPECT_NO_THROW(s.model("good"));
}

TEST(Unreachable, ADatabaseThatIsNotThereIsUnavailableAtOnce) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    PostgresStore s("postgresql://postgres@/vfreg?host=/nonexistent-vfreg-socket-dir");
    FAIL();
  } catch (const StoreError& e) {
    EXPECT_EQ(e.kind(), StoreError::Kind::unavailable);
    EXPECT_NE(std::string(e.what()).find("cannot connect"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(10));
}

TEST(Restart, TheDatabaseGoingAwayMidWritesLeavesNothingTornAndTheStoreComesBack) {
  // A server of this test's own: killing it must not disturb the others'.
  vfreg::testing::PrivatePostgres pg(testing::fresh_dir("pg_restart"));
  const std::string uri = pg.fresh_database("restart");
  PostgresStore s(uri);
  std::atomic<int> news{0};
  s.on_change([&] { ++news; });
  s.create("m", small_model());

  // Writers keep adding versions while the database is killed (immediate: as a crash).
  std::atomic<bool> stop_writing{false};
  std::mutex done_mutex;
  std::set<int> done;  // versions whose add_version returned
  std::atomic<int> unavailable{0};
  std::vector<std::thread> writers;
  for (int w = 0; w < 3; ++w)
    writers.emplace_back([&, w] {
      while (!stop_writing.load()) {
        try {
          const int v = s.add_version("m", version_tagged(w));
          std::lock_guard lock(done_mutex);
          done.insert(v);
        } catch (const StoreError& e) {
          EXPECT_EQ(e.kind(), StoreError::Kind::unavailable) << e.what();
          ++unavailable;
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      }
    });
  eventually([&] {
    std::lock_guard lock(done_mutex);
    return done.size() >= 5;
  });
  pg.kill();
  EXPECT_TRUE(eventually([&] { return unavailable.load() > 3; }, std::chrono::seconds(20)));
  // Away: every call answers at once with unavailable, none hangs.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(kind_of([&] { s.latest_version("m"); }), StoreError::Kind::unavailable);
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));

  EXPECT_TRUE(eventually([&] { return !s.listening(); }, std::chrono::seconds(20)));
  const int news_before = news.load();
  pg.restart();
  EXPECT_TRUE(eventually(
      [&] {
        try {
          s.latest_version("m");
          return true;
        } catch (const StoreError&) {
          return false;
        }
      },
      std::chrono::seconds(20)))
      << "the store did not come back";
  // The listener reconnected and said so (the catch-up for anything missed).
  EXPECT_TRUE(eventually([&] { return s.listening(); }, std::chrono::seconds(20)));
  EXPECT_GT(news.load(), news_before);
  eventually([&] {
    std::lock_guard lock(done_mutex);
    return done.size() >= 10;
  });
  stop_writing = true;
  for (auto& t : writers) t.join();

  // Every version a writer was told of is there and whole; the numbers run 1..latest without a
  // gap and nothing else is visible (a commit lost with the crash is absent, not torn).
  const int latest = s.latest_version("m");
  for (const int v : done) EXPECT_LE(v, latest);
  for (int v = 1; v <= latest; ++v) {
    const FixtureVersion back = s.version("m", v);
    EXPECT_EQ(back.version, v);
    EXPECT_EQ(back.curve.rows(), small_model().curve.rows());
    EXPECT_EQ(back.curve_confidence_mm.size(), back.curve.rows());
  }
  EXPECT_EQ(kind_of([&] { s.version("m", latest + 1); }), StoreError::Kind::not_found);
}

}  // namespace
}  // namespace vfreg::service
