// The section 4 pipeline on every member of the phantom family (geometry/phantom/family.hpp):
// the a-priori model from the member's mesh, laser scan and digitized curve, its points replaced
// by the member's own sampling (and stripped of normals where the member has none), then the
// fixture update from the member's exploration. One row per member — ε_o (eq. 5), the explored
// region's correspondence RMS (warped model points against their true positions) and surface RMS
// (against the deformed tissue), the curve error of the rigid stage alone, the update's time —
// the confidence (per-sample error estimate) and its rank correlation with the true errors — and
// the median / worst of each half (tuning: even seeds; held out: odd seeds), with the estimate's
// scale against the true errors (mean over mean, the share of samples it covers).
//
//   phantom_family [members=24] [only=SEED] [half=0|1] [beta=MM] [lambda=L] [w=W]
//                  [coverage=SIGMAS] [from_first=0|1] [tangential=T] [bend=MM] [bend_lambda=L]
//                  [wide=MM] [wide_bend=MM] [prefer_wide=MM] [prefer_wide_sigma=R] [disagreement=K]
//                  [wide_disagreement=K] [wide_pairs=N] [field_gain=G]
//                  [reg_sigma=MM] [rigid_w=W] [rigid_iter=N] [family=dome|lobes] [first=SEED]
//                  [rigid_planes=0|1] [rigid_disagreement=K] [pose=K] [pose_floor=MM] [dump=DIR]
//   (half: the tuning (0) or held-out (1) half alone; bend: DReg's bending stage, 0 off;
//    family: which generator makes the tissue (family.hpp; lobes: the second family, made another
//    way, for checking what was chosen on the first); first: the first member's seed (1);
//    rigid_w / rigid_iter: the outlier weight and iteration cap of DReg's rigid stage, which the
//    rigid-only column uses too; pose / pose_floor: the confidence's pose term, ConfidenceOptions;
//    dump: also write each member's inputs and truth under DIR/SEED/ for an outside registration,
//    perf/bcpd_baseline.py (perf::dump_member lists the files))
//   (unset: UpdateOptions{}, the defaults the server uses)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "vfreg/fixture/confidence.hpp"
#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/model.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/phantom/family.hpp"
#include "vfreg/registration/cpd.hpp"

#include "family_runs.hpp"

using namespace vfreg;

namespace {

struct Row {
  bool held_out = false, deformed = true;
  double eps_o = 0, explored_rms = 0, surface_rms = 0, rigid_eps_o = 0, seconds = 0;
  const char* kept = "narrow";  // the version kept: the narrow field's, the wide one's, the rigid start
  int iterations = 0;    // both stages
  double sigma_mm = 0;   // the final σ
  Eigen::VectorXd estimated, truth;  // per curve sample: the confidence and the true error
  std::vector<char> explored;        // per curve sample, as the confidence calls it
};

using perf::half_median;

Row run_member(const phantom::Member& m, const fixture::UpdateOptions& uo, const std::string& dump) {
  Row r;
  r.held_out = m.spec.held_out;
  r.deformed = m.spec.deformed();
  const fixture::AprioriModel model = perf::member_model(m);
  if (!dump.empty()) perf::dump_member(dump, m, model);
  const auto t0 = std::chrono::steady_clock::now();
  const fixture::FixtureVersion v = fixture::update_fixture(model, m.scan, 1, uo);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fixture::CurveError ce = fixture::curve_error(v.curve, m.curve_truth);
  r.eps_o = ce.rms;
  r.iterations = v.stats.iterations, r.sigma_mm = std::sqrt(v.stats.sigma2);
  // The version's own estimate; which samples it calls explored from the local part alone.
  const fixture::Confidence local = fixture::estimate_confidence(v.mesh, v.curve, m.scan);
  r.estimated = v.curve_confidence_mm, r.truth = ce.per_sample, r.explored = local.curve_explored;
  r.kept = v.stats.solver == "rigid" ? "rigid" : v.options.dreg.beta_mm != uo.dreg.beta_mm ? "wide" : "narrow";
  // The explored region: model points over explored tissue, against where the tissue took them.
  const geometry::MeshClosestPoint surface(m.deformed_mesh());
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
  if (e.empty()) return;  // `only=` left this half empty
  // The confidence's honesty over every curve sample of the half.
  std::vector<double> est, tru;
  double in_sum = 0, out_sum = 0, est_sum = 0, tru_sum = 0;
  long in_n = 0, out_n = 0, covered = 0;  // covered: samples whose estimate is at least their error
  for (const Row& r : rows) {
    if (r.held_out != held) continue;
    for (Eigen::Index i = 0; i < r.truth.size(); ++i) {
      est.push_back(r.estimated[i]), tru.push_back(r.truth[i]);
      est_sum += r.estimated[i], tru_sum += r.truth[i], covered += r.estimated[i] >= r.truth[i];
      (r.explored[static_cast<std::size_t>(i)] ? in_sum : out_sum) += r.truth[i];
      ++(r.explored[static_cast<std::size_t>(i)] ? in_n : out_n);
    }
  }
  const double rho = fixture::spearman(Eigen::Map<Eigen::VectorXd>(est.data(), static_cast<Eigen::Index>(est.size())),
                                       Eigen::Map<Eigen::VectorXd>(tru.data(), static_cast<Eigen::Index>(tru.size())));
  std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %.2f | %.3f (%ld) | %.3f (%ld) | %.2f | %.0f %% |\n", name,
              e.size(), half_median(e), *std::max_element(e.begin(), e.end()), half_median(x),
              *std::max_element(x.begin(), x.end()), half_median(s),
              worst_vs_rigid > -1e9 ? (std::to_string(worst_vs_rigid).substr(0, 6) + " mm").c_str() : "–",
              rho, in_n ? in_sum / in_n : 0.0, in_n, out_n ? out_sum / out_n : 0.0, out_n,
              tru_sum > 0 ? est_sum / tru_sum : 0.0, 100.0 * static_cast<double>(covered) / static_cast<double>(est.size()));
}

}  // namespace

int main(int argc, char** argv) {
  int members = 24;
  int only = 0;  // one seed alone (0: every member)
  int half = -1;  // 0: the tuning half alone, 1: the held-out half alone
  phantom::FamilyKind kind = phantom::FamilyKind::dome;
  std::uint64_t first = 1;
  std::string dump;  // a folder for each member's inputs (none: not written)
  fixture::UpdateOptions uo;
  for (int i = 1; i < argc; ++i) {  // key=value: members, beta, lambda, w, coverage
    const std::string a = argv[i];
    const auto eq = a.find('=');
    const std::string k = a.substr(0, eq);
    const double v = eq == std::string::npos ? 0.0 : std::atof(a.c_str() + eq + 1);
    const std::string text = eq == std::string::npos ? "" : a.substr(eq + 1);
    if (k == "family" && perf::family_kind(text)) kind = *perf::family_kind(text);
    else if (k == "first" && v >= 1) first = static_cast<std::uint64_t>(v);
    else if (k == "dump" && !text.empty()) dump = text;
    else if (k == "members") members = static_cast<int>(v);
    else if (k == "beta") uo.dreg.beta_mm = v;
    else if (k == "lambda") uo.dreg.lambda = v;
    else if (k == "w") uo.dreg.w = v;
    else if (k == "coverage") uo.dreg.coverage_sigmas = v;
    else if (k == "from_first") uo.dreg.weighted_rigid_from_first = v != 0.0;
    else if (k == "tangential") uo.dreg.tangential_weight = v;
    else if (k == "bend") uo.dreg.bend_beta_mm = v;
    else if (k == "bend_lambda") uo.dreg.bend_lambda = v;
    else if (k == "only") only = static_cast<int>(v);
    else if (k == "half") half = static_cast<int>(v);
    else if (k == "wide") uo.wide_beta_mm = v;
    else if (k == "wide_bend") uo.wide_bend_beta_mm = v;
    else if (k == "prefer_wide") uo.prefer_wide_above_mm = v;
    else if (k == "prefer_wide_sigma") uo.prefer_wide_sigma_ratio = v;
    else if (k == "wide_pairs") uo.wide_max_pairs = v;
    else if (k == "field_gain") uo.field_min_gain = v;
    else if (k == "rigid_planes") uo.rigid_to_planes = v != 0.0;
    else if (k == "reg_sigma") uo.dreg.regularization_sigma_mm = v;
    else if (k == "rigid_w") uo.dreg.rigid.w = v;
    else if (k == "rigid_iter") uo.dreg.rigid.max_iterations = static_cast<int>(v);
    else if (k == "disagreement") uo.confidence.disagreement = v;
    else if (k == "wide_disagreement") uo.wide_kept_disagreement = v;
    else if (k == "rigid_disagreement") uo.rigid_kept_disagreement = v;
    else if (k == "pose") uo.confidence.pose = v;
    else if (k == "pose_floor") uo.confidence.pose_floor_mm = v;
    else {
      std::fprintf(stderr, "phantom_family: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("phantom_family: %d members of the %s family from seed %llu, β = %.1f mm (wide %.1f mm bending %.0f mm, kept above "
              "%.2f mm apart), λ = %.1f, w = %.2f, coverage %.1f σ, tangential %.2f, bending stage "
              "%.0f mm (λ %.2f), disagreement ×%.1f\n\n",
              members, phantom::to_string(kind), static_cast<unsigned long long>(first),
              uo.dreg.beta_mm, uo.wide_beta_mm, uo.wide_bend_beta_mm,
              uo.prefer_wide_above_mm, uo.dreg.lambda,
              uo.dreg.w, uo.dreg.coverage_sigmas, uo.dreg.tangential_weight, uo.dreg.bend_beta_mm,
              uo.dreg.bend_lambda, uo.confidence.disagreement);
  std::printf("| seed | half | member | coverage | curve explored | eps_o mm | explored RMS mm | "
              "surface RMS mm | rigid eps_o mm | field kept | update s | iterations | final σ mm | confidence RMS mm | "
              "its Spearman |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<Row> rows;
  for (const phantom::MemberSpec& s : phantom::family_specs(members, first, kind)) {
    if (only > 0 && s.seed != static_cast<std::uint64_t>(only)) continue;
    if (half >= 0 && s.held_out != (half == 1)) continue;
    const phantom::Member m = phantom::make_member(s);
    const Row r = run_member(m, uo, dump);
    rows.push_back(r);
    std::printf("| %llu | %s | %s | %.0f %% | %.0f %% | %.3f | %.3f | %.3f | %.3f | %s | %.2f | %d | %.3f | %.3f | %.2f |\n",
                static_cast<unsigned long long>(s.seed), s.held_out ? "held out" : "tuning",
                s.describe().c_str(), 100 * m.coverage, 100 * m.curve_explored_share, r.eps_o,
                r.explored_rms, r.surface_rms, r.rigid_eps_o, r.kept, r.seconds, r.iterations, r.sigma_mm,
                std::sqrt(r.estimated.squaredNorm() / static_cast<double>(r.estimated.size())),
                fixture::spearman(r.estimated, r.truth));
    std::fflush(stdout);
  }
  std::printf("\n| half | members | median eps_o | worst eps_o | median explored RMS | worst explored RMS | "
              "median surface RMS | no-deformation members: worst eps_o − rigid | confidence: Spearman | "
              "true error, estimated explored (samples) | estimated unexplored | mean estimate / mean "
              "true error | samples estimated at least their error |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  summary("tuning", rows, false);
  summary("held out", rows, true);
  return 0;
}
