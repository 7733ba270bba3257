// Every option of every request that carries work, refused through real gRPC when it is out of
// range, NaN or infinite: INVALID_ARGUMENT naming the proto field in one style
// (`options.x: must be ...`), no internal name, no job queued, nothing stored.

#include <gtest/gtest.h>

#include <limits>

#include "support/small_phantom.hpp"
#include "test_server.hpp"
#include "vfreg/v1/fixtures.grpc.pb.h"
#include "vfreg/v1/registration.grpc.pb.h"
#include "vfreg/wire/convert.hpp"

namespace vfreg::service {
namespace {

using testing::TestServer;
namespace v1 = ::vfreg::v1;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// The status a streaming call ends with, reading (and dropping) what comes before.
template <class Event, class Start>
grpc::Status streamed(Start&& start) {
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  auto reader = start(&context);
  Event e;
  while (reader->Read(&e)) {
  }
  return reader->Finish();
}

struct Case {
  const char* what;
  std::function<void(v1::RegisterRequest&)> tweak;
  const char* message;  // the whole message
};

TEST(RequestOptions, RegisterRefusesEveryBadOptionNamingItsField) {
  TestServer s;
  auto stub = v1::Registration::NewStub(
      grpc::CreateChannel(s.target(), grpc::InsecureChannelCredentials()));
  v1::RegisterRequest good;
  const geometry::PointSet some{phantom::blob_mesh(1).vertices, {}};
  wire::to_proto(some, good.mutable_fixed());
  wire::to_proto(some, good.mutable_moving());
  const std::string moving = std::to_string(some.size());
  const Case cases[] = {
      {"w NaN", [](auto& r) { r.mutable_options()->set_w(kNaN); },
       "options.w: must be finite and in [0, 1)"},
      {"w 1", [](auto& r) { r.mutable_options()->set_w(1.0); },
       "options.w: must be finite and in [0, 1)"},
      {"w -0.1", [](auto& r) { r.mutable_options()->set_w(-0.1); },
       "options.w: must be finite and in [0, 1)"},
      {"tolerance NaN", [](auto& r) { r.mutable_options()->set_tolerance(kNaN); },
       "options.tolerance: must be finite and in [0, 1]"},
      {"tolerance Inf", [](auto& r) { r.mutable_options()->set_tolerance(kInf); },
       "options.tolerance: must be finite and in [0, 1]"},
      {"tolerance < 0", [](auto& r) { r.mutable_options()->set_tolerance(-1e-9); },
       "options.tolerance: must be finite and in [0, 1]"},
      {"tolerance > 1", [](auto& r) { r.mutable_options()->set_tolerance(1.5); },
       "options.tolerance: must be finite and in [0, 1]"},
      {"beta NaN", [](auto& r) { r.mutable_options()->set_beta_mm(kNaN); },
       "options.beta_mm: must be finite and in (0, 1000] (0: 20)"},
      {"beta -Inf", [](auto& r) { r.mutable_options()->set_beta_mm(-kInf); },
       "options.beta_mm: must be finite and in (0, 1000] (0: 20)"},
      {"beta 1e300", [](auto& r) { r.mutable_options()->set_beta_mm(1e300); },
       "options.beta_mm: must be finite and in (0, 1000] (0: 20)"},
      {"lambda 1e300", [](auto& r) { r.mutable_options()->set_lambda(1e300); },
       "options.lambda: must be finite and in (0, 1e+06] (0: 10)"},
      {"fixed 3 points", [](auto& r) { r.mutable_fixed()->mutable_xyz()->Truncate(9); },
       "fixed: 3 points (at least 4)"},
      {"moving 2 points", [](auto& r) { r.mutable_moving()->mutable_xyz()->Truncate(6); },
       "moving: 2 points (at least 4)"},
      {"lambda Inf", [](auto& r) { r.mutable_options()->set_lambda(kInf); },
       "options.lambda: must be finite and in (0, 1e+06] (0: 10)"},
      {"lambda < 0", [](auto& r) { r.mutable_options()->set_lambda(-3.0); },
       "options.lambda: must be finite and in (0, 1e+06] (0: 10)"},
      {"iterations < 0", [](auto& r) { r.mutable_options()->set_max_iterations(-1); },
       "options.max_iterations: must be in [1, 100000] (0: 150)"},
      {"iterations huge", [](auto& r) { r.mutable_options()->set_max_iterations(100001); },
       "options.max_iterations: must be in [1, 100000] (0: 150)"},
      {"rank < 0", [](auto& r) { r.mutable_options()->set_rank(-2); }, nullptr},
      {"rank > M", [](auto& r) { r.mutable_options()->set_rank(1 << 20); }, nullptr},
      {"solver", [](auto& r) { r.mutable_options()->set_solver(static_cast<v1::Solver>(9)); },
       "options.solver: unknown value 9"},
      {"mode", [](auto& r) { r.set_mode(static_cast<v1::Mode>(-4)); }, "mode: unknown value -4"},
  };
  for (const auto& c : cases) {
    v1::RegisterRequest r = good;
    c.tweak(r);
    const grpc::Status st = streamed<v1::RegisterEvent>(
        [&](grpc::ClientContext* ctx) { return stub->Register(ctx, r); });
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.what;
    const std::string expected =
        c.message ? c.message
                  : "options.rank: " + std::to_string(r.options().rank()) + " is not in [0, " +
                        moving + "] (0: chosen by the engine; at most the moving points)";
    EXPECT_EQ(st.error_message(), expected) << c.what;
  }
  EXPECT_EQ(s.server->counters().accepted, 0);  // refused before any job was queued
  // 0 in every field: the defaults, and a registration that runs.
  v1::RegisterRequest zero = good;
  zero.set_mode(v1::MODE_RIGID);
  EXPECT_TRUE(streamed<v1::RegisterEvent>([&](grpc::ClientContext* ctx) {
                return stub->Register(ctx, zero);
              }).ok());
}

TEST(RequestOptions, CreateModelRefusesEveryBadOptionNamingItsFieldAndStoresNothing) {
  TestServer s;
  auto stub =
      v1::Fixtures::NewStub(grpc::CreateChannel(s.target(), grpc::InsecureChannelCredentials()));
  const phantom::Phantom ph = phantom::make_phantom(vfreg::testing::small_phantom_options());
  v1::CreateModelRequest good;
  good.set_name("m");
  wire::to_proto(ph.model, good.mutable_mesh());
  wire::to_proto(ph.curve_model, good.mutable_curve_digitized());
  good.mutable_options()->set_sample_spacing_mm(2.0);
  struct ModelCase {
    const char* what;
    std::function<void(v1::CreateModelRequest&)> tweak;
    const char* starts;  // the message's start
  };
  const ModelCase cases[] = {
      {"sample NaN", [](auto& r) { r.mutable_options()->set_sample_spacing_mm(kNaN); },
       "options.sample_spacing_mm: must be finite and in (0, 1000] (0: 1)"},
      {"sample -1", [](auto& r) { r.mutable_options()->set_sample_spacing_mm(-1.0); },
       "options.sample_spacing_mm: must be finite and in (0, 1000] (0: 1)"},
      {"sample tiny", [](auto& r) { r.mutable_options()->set_sample_spacing_mm(1e-6); },
       "options.sample_spacing_mm: 1e-06 mm gives "},
      {"sample huge", [](auto& r) { r.mutable_options()->set_sample_spacing_mm(1e6); },
       "options.sample_spacing_mm: must be finite and in (0, 1000] (0: 1)"},
      {"sample 500", [](auto& r) { r.mutable_options()->set_sample_spacing_mm(500.0); },
       "options.sample_spacing_mm: 500 mm gives 0 points"},
      {"curve 1e300", [](auto& r) { r.mutable_options()->set_curve_spacing_mm(1e300); },
       "options.curve_spacing_mm: must be finite and in (0, 1000] (0: 0.5)"},
      {"distance 1e300", [](auto& r) { r.mutable_options()->set_max_curve_distance_mm(1e300); },
       "options.max_curve_distance_mm: must be finite and in (0, 1000] (0: 1)"},
      {"laser scan 5 points",
       [](auto& r) {
         wire::to_proto(geometry::PointSet{phantom::blob_mesh(1).vertices.topRows(5), {}},
                        r.mutable_laser_scan());
       },
       "laser_scan: 5 points (at least 10)"},
      {"curve Inf", [](auto& r) { r.mutable_options()->set_curve_spacing_mm(kInf); },
       "options.curve_spacing_mm: must be finite and in (0, 1000] (0: 0.5)"},
      {"curve tiny", [](auto& r) { r.mutable_options()->set_curve_spacing_mm(1e-9); },
       "options.curve_spacing_mm: 1e-09 mm gives "},
      {"degree 31", [](auto& r) { r.mutable_options()->set_degree(31); },
       "options.degree: must be in [1, 30] (0: 10)"},
      {"degree -1", [](auto& r) { r.mutable_options()->set_degree(-1); },
       "options.degree: must be in [1, 30] (0: 10)"},
      {"laser mode",
       [](auto& r) { r.mutable_options()->set_laser_mode(static_cast<v1::LaserMode>(7)); },
       "options.laser_mode: unknown value 7"},
      {"curve short", [](auto& r) { r.mutable_curve_digitized()->mutable_xyz()->Truncate(9); },
       "curve_digitized: 3 points cannot fit a degree 10 curve (at least 11)"},
      {"curve one point",
       [](auto& r) {
         auto* xyz = r.mutable_curve_digitized()->mutable_xyz();
         for (int i = 3; i < xyz->size(); ++i) xyz->Set(i, xyz->Get(i % 3));
       },
       "curve_digitized: its points all coincide"},
      {"no name", [](auto& r) { r.set_name(""); }, "name: '' is not a model name"},
  };
  for (const auto& c : cases) {
    v1::CreateModelRequest r = good;
    c.tweak(r);
    const grpc::Status st = streamed<v1::ModelEvent>(
        [&](grpc::ClientContext* ctx) { return stub->CreateModel(ctx, r); });
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << c.what;
    EXPECT_EQ(st.error_message().rfind(c.starts, 0), 0u) << c.what << ": " << st.error_message();
  }
  EXPECT_EQ(s.server->counters().accepted, 0);
  EXPECT_TRUE(s.client().list_models().empty());
}

TEST(RequestOptions, UpdateFixtureRefusesAScanTooSmallToRegisterProvisionalOrNot) {
  TestServer s;
  auto stub =
      v1::Fixtures::NewStub(grpc::CreateChannel(s.target(), grpc::InsecureChannelCredentials()));
  v1::UpdateFixtureRequest r;
  r.set_name("m");
  wire::to_proto(geometry::PointSet{phantom::blob_mesh(1).vertices.topRows(9), {}},
                 r.mutable_scan());
  for (const bool provisional : {false, true}) {  // a batch is held to the same
    r.set_provisional(provisional);
    const grpc::Status st = streamed<v1::FixtureEvent>(
        [&](grpc::ClientContext* ctx) { return stub->UpdateFixture(ctx, r); });
    EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << provisional;
    EXPECT_EQ(st.error_message(), "scan: 9 points (at least 10)") << provisional;
  }
  // Enough points, no such model: NOT_FOUND before any job, provisional or not.
  wire::to_proto(geometry::PointSet{phantom::blob_mesh(1).vertices, {}}, r.mutable_scan());
  const grpc::Status st = streamed<v1::FixtureEvent>(
      [&](grpc::ClientContext* ctx) { return stub->UpdateFixture(ctx, r); });
  EXPECT_EQ(st.error_code(), grpc::StatusCode::NOT_FOUND) << st.error_message();
  EXPECT_EQ(s.server->counters().accepted, 0);
}

TEST(RequestOptions, ACurveInAnotherFrameIsRefusedAndLeavesNothing) {
  TestServer s;
  const phantom::Phantom ph = phantom::make_phantom(vfreg::testing::small_phantom_options());
  auto c = s.client();
  api::ModelOptions o = vfreg::testing::small_model_options();
  // The digitized curve without the laser scan it was digitized with.
  const std::string what =
      testing::message_of([&] { c.create_model("m", ph.model, ph.curve_digitized, nullptr, o); });
  EXPECT_EQ(
      testing::code_of([&] { c.create_model("m", ph.model, ph.curve_digitized, nullptr, o); }),
      grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(what.find("curve_digitized: its median distance to the mesh surface is "),
            std::string::npos)
      << what;
  EXPECT_NE(what.find("the curve is not in the mesh's frame: give the laser scan it was digitized "
                      "with"),
            std::string::npos)
      << what;
  // No model, and nothing half-written in the data dir.
  EXPECT_TRUE(c.list_models().empty());
  for (const auto& e : std::filesystem::recursive_directory_iterator(s.dir))
    EXPECT_FALSE(e.is_regular_file()) << e.path();
  // The option: finite and > 0; a looser bound takes the same curve.
  o.max_curve_distance_mm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(testing::message_of([&] {
              c.create_model("m", ph.model, ph.curve_digitized, nullptr, o);
            }).find("options.max_curve_distance_mm: must be finite and in (0, 1000] (0: 1)"),
            std::string::npos);
  o.max_curve_distance_mm = 1000.0;
  EXPECT_EQ(c.create_model("m", ph.model, ph.curve_digitized, nullptr, o).info.name, "m");
}

}  // namespace
}  // namespace vfreg::service
