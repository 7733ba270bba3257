// The section 4 pipeline on every member of the phantom family (geometry/phantom/family.hpp):
// the a-priori model from the member's mesh, laser scan and digitized curve, its points replaced
// by the member's own sampling (and stripped of normals where the member has none), then the
// fixture update from the member's exploration. One row per member — ε_o (eq. 5), the explored
// region's correspondence RMS (warped model points against their true positions) and surface RMS
// (against the deformed tissue), the curve error of the rigid stage alone, the update's time —
// and the median / worst of each half (tuning: even seeds; held out: odd seeds).
//
//   phantom_family [members=24] [beta_mm] [lambda]   (defaults: DeformableOptions{})

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/model.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/phantom/family.hpp"
#include "vfreg/registration/cpd.hpp"

using namespace vfreg;

namespace {

struct Row {
  bool held_out = false, deformed = true;
  double eps_o = 0, explored_rms = 0, surface_rms = 0, rigid_eps_o = 0, seconds = 0;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

Row run_member(const phantom::Member& m, const fixture::UpdateOptions& uo) {
  Row r;
  r.held_out = m.spec.held_out;
  r.deformed = m.spec.bend_mm > 0 || !m.spec.pushes.empty() || m.spec.twist_deg != 0;
  fixture::AprioriModel model = fixture::build_model(m.model, m.curve_digitized, &m.laser_scan);
  model.points = m.model_points;
  const auto t0 = std::chrono::steady_clock::now();
  const fixture::FixtureVersion v = fixture::update_fixture(model, m.scan, 1, uo);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.eps_o = fixture::curve_error(v.curve, m.curve_truth).rms;
  // The explored region: model points over explored tissue, against where the tissue took them.
  geometry::TriangleMesh deformed = m.model;
  deformed.vertices = m.deform(m.model.vertices);
  const geometry::MeshClosestPoint surface(deformed);
  const geometry::Points truth = m.deform(model.points.points);
  double sq = 0, sq_s = 0;
  int n = 0;
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    if (!m.explored(model.points.points(i, 0), model.points.points(i, 1))) continue;
    sq += (v.points.points.row(i) - truth.row(i)).squaredNorm();
    sq_s += std::pow(surface.closest(v.points.points.row(i).transpose()).distance, 2);
    ++n;
  }
  r.explored_rms = n ? std::sqrt(sq / n) : 0.0;
  r.surface_rms = n ? std::sqrt(sq_s / n) : 0.0;
  // The rigid stage alone (DReg's pre-alignment options) carrying the curve.
  const registration::RegistrationResult rigid =
      registration::register_rigid(m.scan.points, model.points.points, uo.dreg.rigid);
  r.rigid_eps_o = fixture::curve_error(rigid.transform.apply(model.curve), m.curve_truth).rms;
  return r;
}

void summary(const char* name, const std::vector<Row>& rows, bool held) {
  std::vector<double> e, x, s;
  double worst_vs_rigid = -1e9;
  for (const Row& r : rows) {
    if (r.held_out != held) continue;
    e.push_back(r.eps_o), x.push_back(r.explored_rms), s.push_back(r.surface_rms);
    if (!r.deformed) worst_vs_rigid = std::max(worst_vs_rigid, r.eps_o - r.rigid_eps_o);
  }
  std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %s |\n", name, e.size(), median(e),
              *std::max_element(e.begin(), e.end()), median(x), *std::max_element(x.begin(), x.end()),
              median(s),
              worst_vs_rigid > -1e9 ? (std::to_string(worst_vs_rigid).substr(0, 6) + " mm").c_str() : "–");
}

}  // namespace

int main(int argc, char** argv) {
  const int members = argc > 1 ? std::atoi(argv[1]) : 24;
  fixture::UpdateOptions uo;
  if (argc > 2) uo.dreg.beta_mm = std::atof(argv[2]);
  if (argc > 3) uo.dreg.lambda = std::atof(argv[3]);
  std::printf("phantom_family: %d members, β = %.1f mm, λ = %.1f\n\n", members, uo.dreg.beta_mm,
              uo.dreg.lambda);
  std::printf("| seed | half | member | coverage | curve explored | eps_o mm | explored RMS mm | "
              "surface RMS mm | rigid eps_o mm | update s |\n|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<Row> rows;
  for (const phantom::MemberSpec& s : phantom::family_specs(members)) {
    const phantom::Member m = phantom::make_member(s);
    const Row r = run_member(m, uo);
    rows.push_back(r);
    std::printf("| %llu | %s | %s | %.0f %% | %.0f %% | %.3f | %.3f | %.3f | %.3f | %.2f |\n",
                static_cast<unsigned long long>(s.seed), s.held_out ? "held out" : "tuning",
                s.describe().c_str(), 100 * m.coverage, 100 * m.curve_explored_share, r.eps_o,
                r.explored_rms, r.surface_rms, r.rigid_eps_o, r.seconds);
    std::fflush(stdout);
  }
  std::printf("\n| half | members | median eps_o | worst eps_o | median explored RMS | worst explored RMS | "
              "median surface RMS | no-deformation members: worst eps_o − rigid |\n|---|---|---|---|---|---|---|---|\n");
  summary("tuning", rows, false);
  summary("held out", rows, true);
  return 0;
}
