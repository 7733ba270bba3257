// The fit check as the clients decode it, from an in-test server whose versions carry ok,
// suspect and a verdict no build knows: the full client and the robot's link read the first two
// as sent, and treat the third as any undecodable version (the link's watch skips it and says so).

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include <map>

#include "vfreg/client/client.hpp"
#include "vfreg/client/fixture_link.hpp"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/v1/registration.grpc.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::client {
namespace {

constexpr int kUnknownVerdict = 9;  // a newer server's

v1::FitCheck check_of(int verdict) {
  v1::FitCheck f;
  f.set_verdict(static_cast<v1::FitVerdict>(verdict));
  f.set_residual_mm(0.12);
  f.set_inlier_fraction(0.98);
  f.set_roughness_mm(0.05);
  if (verdict == v1::FIT_SUSPECT) {
    f.mutable_runner_up()->set_score_gap(0.004);
    f.mutable_runner_up()->set_curve_shift_mm(6.1);
    f.set_reason("a flat patch slides");
  }
  return f;
}

// Version 1 ok, 2 of an unknown verdict, 3 suspect; Register answers suspect.
class CheckedFixtures final : public v1::Fixtures::Service {
 public:
  CheckedFixtures() {
    const int verdicts[] = {v1::FIT_OK, kUnknownVerdict, v1::FIT_SUSPECT};
    for (int v = 1; v <= 3; ++v) {
      v1::FixtureVersion& m = versions_[v];
      m.set_name("m");
      m.set_version(v);
      *m.mutable_fit_check() = check_of(verdicts[v - 1]);
    }
  }
  grpc::Status GetFixture(grpc::ServerContext*, const v1::GetFixtureRequest* req,
                          v1::FixtureVersion* res) override {
    *res = versions_.at(req->version());
    return grpc::Status::OK;
  }
  grpc::Status WatchFixture(grpc::ServerContext*, const v1::WatchFixtureRequest*,
                            grpc::ServerWriter<v1::FixtureVersion>* w) override {
    for (const auto& [v, m] : versions_) w->Write(m);
    return {grpc::StatusCode::NOT_FOUND, "no more"};  // ends the watch
  }

 private:
  std::map<int, v1::FixtureVersion> versions_;
};

class CheckedRegistration final : public v1::Registration::Service {
  grpc::Status Register(grpc::ServerContext*, const v1::RegisterRequest*,
                        grpc::ServerWriter<v1::RegisterEvent>* w) override {
    v1::RegisterEvent e;
    *e.mutable_result()->mutable_fit_check() = check_of(v1::FIT_SUSPECT);
    w->Write(e);
    return grpc::Status::OK;
  }
};

class FitCheckDecode : public ::testing::Test {
 protected:
  void SetUp() override {
    grpc::ServerBuilder b;
    b.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port_);
    b.RegisterService(&fixtures_);
    b.RegisterService(&registration_);
    server_ = b.BuildAndStart();
    ASSERT_GT(port_, 0);
  }
  void TearDown() override {
    server_->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
  }
  ClientOptions options() const {
    ClientOptions o;
    o.target = "127.0.0.1:" + std::to_string(port_);
    return o;
  }
  CheckedFixtures fixtures_;
  CheckedRegistration registration_;
  int port_ = 0;
  std::unique_ptr<grpc::Server> server_;
};

void expect_suspect(const api::FitCheck& f) {
  EXPECT_EQ(f.verdict, api::FitVerdict::suspect);
  EXPECT_EQ(f.residual_mm, 0.12);
  EXPECT_EQ(f.runner_up.score_gap, 0.004);
  EXPECT_EQ(f.runner_up.curve_shift_mm, 6.1);
  EXPECT_EQ(f.reason, "a flat patch slides");
}

TEST_F(FitCheckDecode, TheFullClientReadsEveryResultsCheck) {
  Client c(options());
  const FixtureVersion ok = c.get_fixture("m", 1);
  EXPECT_EQ(ok.fit_check.verdict, api::FitVerdict::ok);
  EXPECT_EQ(ok.fit_check.inlier_fraction, 0.98);
  EXPECT_FALSE(ok.fit_check.runner_up.exists());
  expect_suspect(c.get_fixture("m", 3).fit_check);
  EXPECT_THROW(c.get_fixture("m", 2), wire::WireError);
  expect_suspect(c.register_points({}, {}, {}, false).fit_check);
}

TEST_F(FitCheckDecode, TheLinkSkipsAVersionOfAnUnknownVerdictAndSaysWhy) {
  FixtureLink link(options());
  expect_suspect(link.get_fixture("m", 3).fit_check);
  try {
    link.get_fixture("m", 2);
    FAIL() << "decoded a verdict it does not know";
  } catch (const wire::WireError& e) {
    EXPECT_NE(std::string(e.what()).find("version.fit_check.verdict: 9 is no verdict"),
              std::string::npos)
        << e.what();
  }
  std::vector<int> got, bad;
  std::vector<api::FitVerdict> verdicts;
  LinkWatchOptions w;
  w.on_bad_version = [&](int v, const std::string&) { bad.push_back(v); };
  EXPECT_THROW(link.watch(
                   "m", 0,
                   [&](FixtureData&& f) {
                     got.push_back(f.version);
                     verdicts.push_back(f.fit_check.verdict);
                     return true;
                   },
                   w),
               ClientError);  // the stream's NOT_FOUND
  EXPECT_EQ(got, (std::vector<int>{1, 3}));
  EXPECT_EQ(verdicts,
            (std::vector<api::FitVerdict>{api::FitVerdict::ok, api::FitVerdict::suspect}));
  EXPECT_EQ(bad, (std::vector<int>{2}));
}

}  // namespace
}  // namespace vfreg::client
