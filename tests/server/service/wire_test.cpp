// Wire conversions: exact round trips, and every malformed message refused with its field named.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "vfreg/phantom/blob.hpp"
#include "vfreg/registration/by_mode.hpp"
#include "vfreg/service/engine_wire.hpp"
#include "vfreg/wire/convert.hpp"

namespace vfreg::wire {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const WireError& e) {
    return e.what();
  }
  return "";
}

TEST(Wire, PointSetsAndMeshesRoundTripExactly) {
  const geometry::TriangleMesh blob = phantom::blob_mesh(2);
  v1::PointSet ps;
  to_proto(geometry::PointSet{blob.vertices, blob.vertex_normals}, &ps);
  const geometry::PointSet back = from_proto(ps, "p");
  EXPECT_EQ(back.points, blob.vertices);
  EXPECT_EQ(back.normals, blob.vertex_normals);
  v1::Mesh m;
  to_proto(blob, &m);
  const geometry::TriangleMesh mesh = from_proto(m, "mesh");
  EXPECT_EQ(mesh.vertices, blob.vertices);
  EXPECT_EQ(mesh.faces, blob.faces);
  EXPECT_EQ(mesh.vertex_normals.rows(), blob.vertices.rows());  // recomputed
}

TEST(Wire, EveryTransformKindRoundTripsAndAppliesTheSame) {
  const geometry::TriangleMesh blob = phantom::blob_mesh(2);
  const geometry::PointSet Y{blob.vertices, {}}, X{phantom::bend_blob(blob.vertices), {}};
  for (auto mode :
       {registration::Mode::rigid, registration::Mode::affine, registration::Mode::nonrigid}) {
    registration::ModeOptions o;
    o.mode = mode;
    const auto r = registration::register_by_mode(X, Y, o);
    v1::Transform m;
    to_proto(r.transform, &m);
    const registration::Transform t = from_proto(m, "transform");
    EXPECT_EQ(t.kind(), r.transform.kind());
    EXPECT_EQ(t.apply(Y.points), r.transform.apply(Y.points)) << registration::to_string(mode);
  }
}

TEST(Wire, StatsAndCorrespondencesRoundTrip) {
  registration::RegistrationStats s;
  s.iterations = 12, s.sigma2 = 0.25, s.solver = "lowrank", s.rank = 40, s.pairs = 1LL << 40;
  s.termination = registration::Termination::converged;
  v1::RegistrationStats m;
  to_proto(s, &m);
  const auto b = from_proto(m);
  EXPECT_EQ(b.iterations, 12);
  EXPECT_EQ(b.solver, "lowrank");
  EXPECT_EQ(b.pairs, 1LL << 40);
  EXPECT_EQ(b.termination, registration::Termination::converged);
  registration::Correspondences c;
  c.index = Eigen::VectorXi::LinSpaced(5, 0, 4);
  c.posterior = Eigen::VectorXd::Constant(5, 0.5);
  c.reverse = Eigen::VectorXi::Zero(3);
  v1::Correspondences cm;
  to_proto(c, &cm);
  EXPECT_EQ(from_proto(cm, "c").index, c.index);
  cm.add_posterior(1.0);
  EXPECT_NE(error_of([&] { from_proto(cm, "c"); }).find("c.posterior: 6 values for 5"),
            std::string::npos);
}

TEST(Wire, FitChecksRoundTripAndAnUnknownVerdictIsRefused) {
  api::FitCheck ok;
  ok.verdict = api::FitVerdict::ok;
  ok.residual_mm = 0.12, ok.inlier_fraction = 0.98, ok.roughness_mm = 0.05;
  api::FitCheck suspect = ok;
  suspect.verdict = api::FitVerdict::suspect;
  suspect.runner_up = {0.004, 6.1};
  suspect.reason = "another pose explains the scan as well";
  for (const api::FitCheck& f : {ok, suspect}) {
    v1::FitCheck m;
    to_proto(f, &m);
    const api::FitCheck b = from_proto(m, "result.fit_check");
    EXPECT_EQ(b.verdict, f.verdict);
    EXPECT_EQ(b.residual_mm, f.residual_mm);
    EXPECT_EQ(b.inlier_fraction, f.inlier_fraction);
    EXPECT_EQ(b.roughness_mm, f.roughness_mm);
    EXPECT_EQ(b.runner_up.exists(), f.runner_up.exists());
    if (f.runner_up.exists()) {
      EXPECT_EQ(b.runner_up.score_gap, f.runner_up.score_gap);
      EXPECT_EQ(b.runner_up.curve_shift_mm, f.runner_up.curve_shift_mm);
    }
    EXPECT_EQ(b.reason, f.reason);
  }
  // No distinct runner-up: none on the wire, none read.
  v1::FitCheck m;
  to_proto(ok, &m);
  EXPECT_FALSE(m.has_runner_up());
  EXPECT_TRUE(std::isnan(from_proto(m, "f").runner_up.score_gap));
  // Unset (an older server): unchecked, its numbers NaN.
  const api::FitCheck unset = from_proto(v1::FitCheck{}, "f");
  EXPECT_EQ(unset.verdict, api::FitVerdict::unchecked);
  EXPECT_TRUE(std::isnan(unset.residual_mm));
  // A verdict this build does not know (a newer server's): refused, naming the field.
  m.set_verdict(static_cast<v1::FitVerdict>(9));
  EXPECT_NE(error_of([&] {
              from_proto(m, "version.fit_check");
            }).find("version.fit_check.verdict: 9 is no verdict"),
            std::string::npos);
  // A fixture version carries its check.
  fixture::FixtureVersion v;
  v.fit_check = suspect;
  v1::FixtureVersion vm;
  to_proto("liver", v, &vm);
  EXPECT_EQ(vm.fit_check().verdict(), v1::FIT_SUSPECT);
  EXPECT_EQ(vm.fit_check().runner_up().curve_shift_mm(), 6.1);
  EXPECT_EQ(vm.fit_check().reason(), suspect.reason);
}

TEST(Wire, MalformedGeometryIsRefusedNamingTheField) {
  v1::PointSet ps;
  for (double v : {1.0, 2.0, 3.0, 4.0}) ps.add_xyz(v);
  EXPECT_NE(error_of([&] { from_proto(ps, "scan"); }).find("scan: 4 values, not a multiple of 3"),
            std::string::npos);
  ps.add_xyz(std::numeric_limits<double>::infinity());
  ps.add_xyz(0.0);
  EXPECT_NE(error_of([&] { from_proto(ps, "scan"); }).find("scan: point 1 is not finite"),
            std::string::npos);
  ps.set_xyz(4, 5.0);
  ps.add_normals(0.0);
  ps.add_normals(0.0);
  ps.add_normals(1.0);
  EXPECT_NE(error_of([&] { from_proto(ps, "scan"); }).find("scan.normals: 1 normals for 2 points"),
            std::string::npos);
  Limits tiny;
  tiny.max_points = 1;
  ps.clear_normals();
  EXPECT_NE(error_of([&] { from_proto(ps, "scan", tiny); }).find("more than the limit"),
            std::string::npos);
  v1::Mesh m;
  for (double v : {0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0}) m.add_vertices(v);
  m.add_faces(0);
  m.add_faces(1);
  EXPECT_NE(error_of([&] { from_proto(m, "mesh"); }).find("mesh.faces: 2 indices"),
            std::string::npos);
  m.add_faces(7);
  EXPECT_NE(error_of([&] { from_proto(m, "mesh"); }).find("indexes vertex 7 of 3"),
            std::string::npos);
}

TEST(Wire, FixtureVersionsCarryTheirErrorEstimates) {
  fixture::FixtureVersion v;
  v.version = 3;
  v.mesh = phantom::blob_mesh(1);
  v.points.points = v.mesh.vertices;
  v.curve = v.mesh.vertices.topRows(7);
  v.curve_confidence_mm = Eigen::VectorXd::LinSpaced(7, 0.1, 2.5);
  v.vertex_confidence_mm = Eigen::VectorXd::Constant(v.mesh.vertex_count(), 0.3);
  v1::FixtureVersion m;
  to_proto("liver", v, &m);
  EXPECT_EQ(m.version(), 3);
  EXPECT_EQ(errors_from_proto(m.curve_confidence_mm(), 7, "c"), v.curve_confidence_mm);
  EXPECT_EQ(errors_from_proto(m.vertex_confidence_mm(), v.mesh.vertex_count(), "v"),
            v.vertex_confidence_mm);
  // None given (a version stored before the estimate): none read.
  EXPECT_EQ(errors_from_proto({}, 7, "c").size(), 0);
  // Hostile: too few, not finite, negative.
  google::protobuf::RepeatedField<double> bad;
  bad.Add(0.2);
  EXPECT_NE(error_of([&] {
              errors_from_proto(bad, 7, "version.curve_confidence_mm");
            }).find("version.curve_confidence_mm: 1 values for 7"),
            std::string::npos);
  for (double x : {std::nan(""), -0.1, std::numeric_limits<double>::infinity()}) {
    bad.Clear();
    for (Eigen::Index i = 0; i < v.mesh.vertex_count(); ++i) bad.Add(i == 2 ? x : 0.5);
    EXPECT_NE(error_of([&] {
                errors_from_proto(bad, v.mesh.vertex_count(), "version.vertex_confidence_mm");
              }).find("version.vertex_confidence_mm: value 2"),
              std::string::npos)
        << x;
  }
}

TEST(Wire, FixtureVersionsSayWhetherTheyAreProvisional) {
  fixture::FixtureVersion v;
  v1::FixtureVersion m;
  to_proto("liver", v, &m);
  EXPECT_FALSE(m.provisional());  // final, as every version before batches existed
  v.provisional = true;
  to_proto("liver", v, &m);
  EXPECT_TRUE(m.provisional());
}

TEST(Wire, MalformedTransformsAreRefused) {
  v1::Transform t;
  t.add_stages();
  EXPECT_NE(error_of([&] { from_proto(t, "transform"); }).find("transform.stages[0]: empty stage"),
            std::string::npos);
  t.clear_stages();
  auto* r = t.add_stages()->mutable_rigid();
  for (int i = 0; i < 9; ++i) r->add_rotation(i % 4 == 0 ? 1.0 : 0.0);
  for (int i = 0; i < 3; ++i) r->add_translation(0.0);
  EXPECT_NE(error_of([&] { from_proto(t, "transform"); }).find("scale: must be finite and > 0"),
            std::string::npos);
  r->set_scale(1.0);
  EXPECT_EQ(error_of([&] { from_proto(t, "transform"); }), "");
  auto* n = t.add_stages()->mutable_nonrigid();
  for (int i = 0; i < 3; ++i) n->add_normalization_center(0.0);
  n->set_normalization_scale(1.0);
  n->set_kernel_width(0.5);
  for (int i = 0; i < 6; ++i) n->mutable_centers()->add_xyz(i);
  for (int i = 0; i < 3; ++i) n->add_coefficients(0.1);
  EXPECT_NE(error_of([&] { from_proto(t, "transform"); }).find("1 rows for 2 centres"),
            std::string::npos);
  for (int i = 0; i < 3; ++i) n->add_coefficients(0.1);
  n->set_kernel_width(-1.0);
  EXPECT_NE(
      error_of([&] { from_proto(t, "transform"); }).find("kernel_width: must be finite and > 0"),
      std::string::npos);
}

}  // namespace
}  // namespace vfreg::wire
