// The global start (issue 33, items 1 and 3's counts): the fixture update of section 4.2 on partial
// scans of the phantom families — one or two flank zones of the organ, 15–50 % of its area
// (geometry/phantom/partial.hpp), the member's rigid motion of 5–30° and 5–20 mm — with DReg's
// rigid stage from the model's own pose (none, today's pipeline) and after each global start
// (registration/global_start.hpp), in the same run. Per member and method: the covered RMS
// (model points over scanned tissue against where the tissue took them), ε_o (eq. 5, the whole
// curve), the update's time, and for a global start its best and runner-up hypotheses (score, and
// how far the runner-up would move the curve from the best). Per half (tuning: even seeds; held
// out: odd seeds) and method: catastrophic results (covered RMS > 5 mm or ε_o > 3 mm), medians,
// and the update time against none's. Then the time at 5k points: a full-coverage member's scan
// and model cut to 5000 points each, each method's update repeated, the ratio to none's. blob=N:
// the closed blob's flank scans in the rigid mode (point to point and point to plane) and DReg;
// rigid=N: the rigid mode on N partial members per family, ending point to point against plane.
//
//   global_start [members=24] [family=dome|lobes|both] [first=SEED] [half=0|1] [only=SEED]
//                [methods=none,multistart,features] [time5k=REPS] [rows=0|1] [blob=CASES]
//                [rigid=MEMBERS] [anchors=N] [rings=N] [max_rot=DEG] [coarse=MM] [inlier=MM]
//                [start_sigma=MM] [refined=N] [screen_points=N] [screen_iter=N] [refine_points=N]
//                [refine_iter=N] [voxel=MM] [radius=MM] [ransac=N] [ransac_inlier=MM]
//                [feature_poses=N] [dump=DIR]
//   (unset: GlobalStartOptions{} for every field but the method; time5k 0: no timing section;
//    dump: also write each partial member's inputs and truth under DIR/FAMILY/SEED/ for
//    perf/bcpd_baseline.py, as perf::dump_member lists them)

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/blob.hpp"
#include "vfreg/phantom/partial.hpp"
#include "vfreg/registration/by_mode.hpp"

#include "family_runs.hpp"

using namespace vfreg;
using geometry::PointSet;
using registration::GlobalStartMethod;

namespace {

struct Run {
  double covered_rms = 0, eps_o = 0, seconds = 0;
  double best_score = 0, runner_score = 0, runner_curve_mm = 0;  // hypotheses (none: 0)
  int hypotheses = 0;
  api::FitCheck check;
  double est_rms = 0, est_p95 = 0, true_rms = 0;  // the curve's estimated and true error (RMS)
  Eigen::VectorXd estimated, truth;               // per curve sample
  bool catastrophic() const { return covered_rms > 5.0 || eps_o > 3.0; }
};

struct Row {
  bool held_out = false;
  std::map<GlobalStartMethod, Run> runs;
};

double curve_rms(const geometry::Points& a, const geometry::Points& b) {
  return std::sqrt((a - b).rowwise().squaredNorm().mean());
}

// RMS over the model points over scanned tissue of `moved` against where the tissue took them.
double covered_rms(const phantom::Member& m, const fixture::AprioriModel& model,
                   const geometry::Points& moved) {
  const geometry::Points truth = m.deform(model.points.points);
  double sq = 0;
  int n = 0;
  for (Eigen::Index i = 0; i < truth.rows(); ++i) {
    if (!m.explored(model.points.points(i, 0), model.points.points(i, 1))) continue;
    sq += (moved.row(i) - truth.row(i)).squaredNorm(), ++n;
  }
  return n ? std::sqrt(sq / n) : 0.0;
}

Run run(const phantom::Member& m, const fixture::AprioriModel& model, const PointSet& scan,
        const fixture::UpdateOptions& uo) {
  Run r;
  const auto t0 = std::chrono::steady_clock::now();
  const fixture::FixtureVersion v = fixture::update_fixture(model, scan, 1, uo);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const fixture::CurveError ce = fixture::curve_error(v.curve, m.curve_truth);
  r.eps_o = ce.rms;
  r.truth = ce.per_sample;
  r.estimated = v.curve_confidence_mm;
  r.true_rms = std::sqrt(ce.per_sample.squaredNorm() /
                         static_cast<double>(std::max<Eigen::Index>(1, ce.per_sample.size())));
  r.covered_rms = covered_rms(m, model, v.points.points);
  r.check = v.fit_check;
  if (v.curve_confidence_mm.size() > 0) {
    std::vector<double> c(v.curve_confidence_mm.data(),
                          v.curve_confidence_mm.data() + v.curve_confidence_mm.size());
    r.est_rms = std::sqrt(v.curve_confidence_mm.squaredNorm() / static_cast<double>(c.size()));
    std::sort(c.begin(), c.end());
    r.est_p95 = c[static_cast<std::size_t>(0.95 * static_cast<double>(c.size() - 1))];
  }
  const auto& h = v.global_start.hypotheses;
  r.hypotheses = static_cast<int>(h.size());
  if (!h.empty()) r.best_score = h[0].score;
  if (h.size() > 1) {
    r.runner_score = h[1].score;
    r.runner_curve_mm = curve_rms(h[0].pose.apply(model.curve), h[1].pose.apply(model.curve));
  }
  return r;
}

std::vector<GlobalStartMethod> parse_methods(const std::string& text) {
  std::vector<GlobalStartMethod> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');)
    out.push_back(registration::parse_global_start(item));
  return out;
}

struct Calibration {
  bool held = false;
  GlobalStartMethod method{};
  double spearman_pooled = 0, spearman_median = 0, rms_ratio = 0;
};
std::vector<Calibration> calibration;

void summary(const std::vector<Row>& rows, bool held,
             const std::vector<GlobalStartMethod>& methods) {
  double base_seconds = 0;
  for (const Row& r : rows)
    if (r.held_out == held) base_seconds += r.runs.at(methods.front()).seconds;
  for (const GlobalStartMethod method : methods) {
    std::vector<double> cov, eps, sec;
    int bad = 0,
        off = 0;  // off: covered RMS over 5 mm (the pose wrong, whatever the curve's extrapolation)
    int bad_suspect = 0, good = 0, false_alarms = 0;
    for (const Row& r : rows) {
      if (r.held_out != held) continue;
      const Run& x = r.runs.at(method);
      cov.push_back(x.covered_rms), eps.push_back(x.eps_o), sec.push_back(x.seconds),
          bad += x.catastrophic();
      off += x.covered_rms > 5.0;
      if (x.catastrophic())
        bad_suspect += x.check.suspect();
      else
        ++good, false_alarms += x.check.suspect();
    }
    if (cov.empty()) return;
    // The confidence's honesty over the half: Spearman over every curve sample pooled, the
    // median of the members' own, and the pooled RMS of the estimates over that of the errors.
    std::vector<double> est, tru, rho;
    for (const Row& r : rows) {
      const Run& x = r.runs.at(method);
      if (r.held_out != held || x.estimated.size() != x.truth.size() || x.truth.size() == 0)
        continue;
      est.insert(est.end(), x.estimated.data(), x.estimated.data() + x.estimated.size());
      tru.insert(tru.end(), x.truth.data(), x.truth.data() + x.truth.size());
      rho.push_back(fixture::spearman(x.estimated, x.truth));
    }
    const Eigen::Map<const Eigen::VectorXd> e(est.data(), static_cast<Eigen::Index>(est.size())),
        t(tru.data(), static_cast<Eigen::Index>(tru.size()));
    calibration.push_back(
        {held, method, est.empty() ? 0.0 : fixture::spearman(e, t),
         rho.empty() ? 0.0 : perf::half_median(rho),
         t.squaredNorm() > 0 ? std::sqrt(e.squaredNorm() / t.squaredNorm()) : 0.0});
    double total = 0;
    for (const double s : sec) total += s;
    std::printf(
        "| %s | %s | %zu | %d | %d | %d of %d | %d of %d | %.3f | %.3f | %.3f | %.2f | %.2f |\n",
        held ? "held out" : "tuning", registration::to_string(method), cov.size(), bad, off,
        bad_suspect, bad, false_alarms, good, perf::half_median(cov), perf::half_median(eps),
        *std::max_element(eps.begin(), eps.end()), perf::half_median(sec),
        base_seconds > 0 ? total / base_seconds : 0.0);
  }
}

// Update time at 5k × 5k: a full-coverage member (the family's own scan) cut to 5000 points.
void time_5k(int reps, const std::vector<GlobalStartMethod>& methods,
             const fixture::UpdateOptions& base) {
  std::printf(
      "\n| update at 5k × 5k (family member 2, dome) | method | median s | ratio to %s "
      "|\n|---|---|---|---|\n",
      registration::to_string(methods.front()));
  const phantom::Member m = phantom::make_member(phantom::family_specs(2, 1)[1]);
  fixture::ModelOptions mo;
  mo.sample_count = 5000;
  const fixture::AprioriModel model =
      fixture::build_model(m.model, m.curve_digitized, &m.laser_scan, mo);
  PointSet scan = m.scan;
  if (scan.size() > 5000) {  // an even 5000
    PointSet cut;
    cut.points.resize(5000, 3);
    if (scan.has_normals()) cut.normals.resize(5000, 3);
    for (Eigen::Index i = 0; i < 5000; ++i) {
      const Eigen::Index k = i * scan.size() / 5000;
      cut.points.row(i) = scan.points.row(k);
      if (scan.has_normals()) cut.normals.row(i) = scan.normals.row(k);
    }
    scan = cut;
  }
  std::map<GlobalStartMethod, std::vector<double>> t;
  for (int r = 0; r < reps; ++r)  // interleaved, so the ratio is from one run
    for (const GlobalStartMethod method : methods) {
      fixture::UpdateOptions uo = base;
      uo.dreg.global_start.method = method;
      const auto t0 = std::chrono::steady_clock::now();
      (void)fixture::update_fixture(model, scan, 1, uo);
      t[method].push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  const double base_s = perf::half_median(t[methods.front()]);
  for (const GlobalStartMethod method : methods)
    std::printf("| %lld × %lld | %s | %.3f | %.2f |\n", static_cast<long long>(model.points.size()),
                static_cast<long long>(scan.size()), registration::to_string(method),
                perf::half_median(t[method]), perf::half_median(t[method]) / base_s);
}

// The closed organ: the blob (phantom/blob.hpp) as the model, a scan of one flank of it
// (the points whose normal lies within 60° of a drawn side direction, 0.1 mm noise), bent
// (bend_blob) or not, then moved by up to 30° and 20 mm. Rigid and nonrigid modes, each method;
// the covered RMS is the flank's model points against their true places.
void blob_cases(int cases, const std::vector<GlobalStartMethod>& methods,
                const registration::GlobalStartOptions& g) {
  std::printf("\n| blob case | bent | turn ° | shift mm | scan points |");
  for (const GlobalStartMethod method : methods)
    std::printf(" %s: rigid covered RMS mm | rigid, point to plane | nonrigid covered RMS mm | s |",
                registration::to_string(method));
  std::printf("\n|---|---|---|---|---|");
  for (std::size_t i = 0; i < methods.size(); ++i) std::printf("---|---|---|---|");
  std::printf("\n");
  const geometry::TriangleMesh mesh = phantom::blob_mesh(5);
  const PointSet model = geometry::sample_surface(mesh, {.count = 5000, .seed = 7});
  const PointSet dense = geometry::sample_surface(mesh, {.count = 12000, .seed = 8});
  std::map<GlobalStartMethod, std::array<int, 3>> bad;
  for (int c = 1; c <= cases; ++c) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(c) * 7919 + 3);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const double side = std::atan2(u(rng), u(rng));
    const geometry::Vec3 d(std::cos(side), std::sin(side), 0.3 * u(rng));
    const bool bent = c % 2 == 0;
    geometry::Similarity truth;
    const double turn = 15.0 + 15.0 * u(rng), shift = 10.0 + 10.0 * u(rng);
    truth.R = geometry::rotation_about(geometry::Vec3(u(rng), u(rng), u(rng)),
                                       turn * 3.14159265358979 / 180);
    truth.t = geometry::Vec3(u(rng), u(rng), u(rng)).normalized() * shift;
    auto moved = [&](const geometry::Points& p) {
      return truth.apply(bent ? phantom::bend_blob(p) : p);
    };
    std::vector<Eigen::Index> rows, covered;
    for (Eigen::Index i = 0; i < dense.size(); ++i)
      if (dense.normals.row(i).dot(d.normalized()) > 0.5) rows.push_back(i);
    for (Eigen::Index i = 0; i < model.size(); ++i)
      if (model.normals.row(i).dot(d.normalized()) > 0.5) covered.push_back(i);
    PointSet scan;
    scan.points.resize(static_cast<Eigen::Index>(rows.size()), 3);
    std::normal_distribution<double> noise(0.0, 0.1);
    for (std::size_t i = 0; i < rows.size(); ++i)
      scan.points.row(static_cast<Eigen::Index>(i)) = dense.points.row(rows[i]);
    scan.points = moved(scan.points);
    for (Eigen::Index i = 0; i < scan.points.rows(); ++i)
      for (int k = 0; k < 3; ++k) scan.points(i, k) += noise(rng);
    const geometry::Points truth_model = moved(model.points);
    std::printf("| %d | %s | %.1f | %.1f | %lld |", c, bent ? "yes" : "no", turn, shift,
                static_cast<long long>(scan.size()));
    for (const GlobalStartMethod method : methods) {
      registration::ModeOptions mo;
      mo.global_start = g;
      mo.global_start.method = method;
      double rms[3] = {0, 0, 0};
      const auto t0 = std::chrono::steady_clock::now();
      for (int k = 0; k < 3; ++k) {  // rigid point to point, rigid point to plane, nonrigid
        mo.mode = k < 2 ? registration::Mode::rigid : registration::Mode::nonrigid;
        mo.rigid_ending = k == 1 ? registration::RigidEnding::point_to_plane
                                 : registration::RigidEnding::point_to_point;
        const registration::RegistrationResult r = registration::register_by_mode(scan, model, mo);
        double sq = 0;
        for (const Eigen::Index i : covered)
          sq += (r.moved.row(i) - truth_model.row(i)).squaredNorm();
        rms[k] = std::sqrt(sq / static_cast<double>(covered.size()));
        bad[method][static_cast<std::size_t>(k)] += rms[k] > 5.0;
      }
      std::printf(" %.3f | %.3f | %.3f | %.2f |", rms[0], rms[1], rms[2],
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  for (const GlobalStartMethod method : methods)
    std::printf(
        "blob, %s: covered RMS over 5 mm in %d (rigid), %d (rigid, point to plane) and %d "
        "(nonrigid) of %d\n",
        registration::to_string(method), bad[method][0], bad[method][1], bad[method][2], cases);
}

// The rigid mode (register_by_mode) on the families' partial scans, point to point against point
// to plane (ModeOptions::rigid_ending), per method: covered RMS (the deformation included).
void rigid_endings(int members, std::uint64_t first, const std::vector<phantom::FamilyKind>& kinds,
                   const std::vector<GlobalStartMethod>& methods,
                   const registration::GlobalStartOptions& g) {
  std::printf("\n| family | seed | coverage |");
  for (const GlobalStartMethod method : methods)
    std::printf(" %s: rigid covered RMS mm, point to point | point to plane |",
                registration::to_string(method));
  std::printf("\n|---|---|---|");
  for (std::size_t i = 0; i < methods.size(); ++i) std::printf("---|---|");
  std::printf("\n");
  std::map<GlobalStartMethod, std::array<std::vector<double>, 2>> all;
  for (const phantom::FamilyKind kind : kinds)
    for (const phantom::MemberSpec& s : phantom::partial_specs(members, first, kind)) {
      const phantom::Member m = phantom::make_member(s);
      const fixture::AprioriModel model = perf::member_model(m);
      std::printf("| %s | %llu | %.0f %% |", phantom::to_string(kind),
                  static_cast<unsigned long long>(s.seed), 100 * m.coverage);
      for (const GlobalStartMethod method : methods)
        for (int k = 0; k < 2; ++k) {
          registration::ModeOptions mo;
          mo.mode = registration::Mode::rigid;
          mo.global_start = g;
          mo.global_start.method = method;
          mo.rigid_ending = k == 1 ? registration::RigidEnding::point_to_plane
                                   : registration::RigidEnding::point_to_point;
          const double rms =
              covered_rms(m, model, registration::register_by_mode(m.scan, model.points, mo).moved);
          all[method][static_cast<std::size_t>(k)].push_back(rms);
          std::printf(" %.3f |", rms);
        }
      std::printf("\n");
      std::fflush(stdout);
    }
  for (const GlobalStartMethod method : methods)
    for (int k = 0; k < 2; ++k) {
      std::vector<double>& v = all[method][static_cast<std::size_t>(k)];
      const auto over = std::count_if(v.begin(), v.end(), [](double x) { return x > 5.0; });
      std::printf("families, %s, rigid %s: median covered RMS %.3f mm, over 5 mm in %lld of %zu\n",
                  registration::to_string(method), k == 1 ? "point to plane" : "point to point",
                  v.empty() ? 0.0 : perf::half_median(v), static_cast<long long>(over), v.size());
    }
}

}  // namespace

int main(int argc, char** argv) {
  int members = 24, only = 0, half = -1, time5k = 0, blob = 0, rigid = 0;
  bool rows_out = true;
  std::uint64_t first = 1;
  std::string dump;  // a folder for each member's inputs (none: not written)
  std::vector<phantom::FamilyKind> kinds{phantom::FamilyKind::dome, phantom::FamilyKind::lobes};
  std::vector<GlobalStartMethod> methods{GlobalStartMethod::none, GlobalStartMethod::multistart,
                                         GlobalStartMethod::features};
  fixture::UpdateOptions uo;
  registration::GlobalStartOptions& g = uo.dreg.global_start;
  // key=value arguments: the numeric ones through this table, the rest below.
  const std::map<std::string, std::function<void(double)>> numeric{
      {"members", [&](double v) { members = static_cast<int>(v); }},
      {"half", [&](double v) { half = static_cast<int>(v); }},
      {"only", [&](double v) { only = static_cast<int>(v); }},
      {"time5k", [&](double v) { time5k = static_cast<int>(v); }},
      {"blob", [&](double v) { blob = static_cast<int>(v); }},
      {"rigid", [&](double v) { rigid = static_cast<int>(v); }},
      {"rows", [&](double v) { rows_out = v != 0.0; }},
      {"anchors", [&](double v) { g.anchors = static_cast<int>(v); }},
      {"rings", [&](double v) { g.rotation_rings = static_cast<int>(v); }},
      {"max_rot", [&](double v) { g.max_rotation_deg = v; }},
      {"coarse", [&](double v) { g.coarse_sigma_mm = v; }},
      {"inlier", [&](double v) { g.inlier_mm = v; }},
      {"start_sigma", [&](double v) { g.start_sigma_mm = v; }},
      {"refined", [&](double v) { g.refined = static_cast<int>(v); }},
      {"screen_points", [&](double v) { g.screen_points = static_cast<Eigen::Index>(v); }},
      {"screen_iter", [&](double v) { g.screen_iterations = static_cast<int>(v); }},
      {"refine_points", [&](double v) { g.refine_points = static_cast<Eigen::Index>(v); }},
      {"refine_iter", [&](double v) { g.refine_iterations = static_cast<int>(v); }},
      {"voxel", [&](double v) { g.voxel_mm = v; }},
      {"radius", [&](double v) { g.feature_radius_mm = v; }},
      {"ransac", [&](double v) { g.ransac_iterations = static_cast<int>(v); }},
      {"ransac_inlier", [&](double v) { g.ransac_inlier_mm = v; }},
      {"feature_poses", [&](double v) { g.feature_poses = static_cast<int>(v); }},
      {"check", [&](double v) { uo.fit_check.enabled = v != 0.0; }},
      {"max_offset",
       [&](double v) { g.max_offset_mm = v, uo.fit_check.hypotheses.max_offset_mm = v; }},
      {"max_turn", [&](double v) { g.max_turn_deg = v, uo.fit_check.hypotheses.max_turn_deg = v; }},
      {"extrapolation", [&](double v) { uo.confidence.extrapolation = v; }},
      {"pose", [&](double v) { uo.confidence.pose = v; }},
      {"check_distinct", [&](double v) { uo.fit_check.distinct_mm = v; }},
      {"check_margin", [&](double v) { uo.fit_check.score_margin = v; }},
      {"check_ratio_score", [&](double v) { uo.fit_check.score_ratio = v; }},
      {"check_inliers", [&](double v) { uo.fit_check.min_inlier_fraction = v; }},
      {"check_ratio", [&](double v) { uo.fit_check.max_residual_ratio = v; }},
  };
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    const std::string k = a.substr(0, eq), text = eq == std::string::npos ? "" : a.substr(eq + 1);
    if (const auto f = numeric.find(k); f != numeric.end()) {
      f->second(std::atof(text.c_str()));
    } else if (k == "family" && (text == "both" || perf::family_kind(text))) {
      kinds = text == "both" ? std::vector{phantom::FamilyKind::dome, phantom::FamilyKind::lobes}
                             : std::vector{*perf::family_kind(text)};
    } else if (k == "first" && std::atof(text.c_str()) >= 1) {
      first = static_cast<std::uint64_t>(std::atof(text.c_str()));
    } else if (k == "methods") {
      methods = parse_methods(text);
    } else if (k == "dump" && !text.empty()) {
      dump = text;
    } else {
      std::fprintf(stderr, "global_start: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::printf(
      "global_start: %d members per family from seed %llu; multistart %d rings to %.0f° × %d "
      "anchors; "
      "features voxel %.1f mm radius %.1f mm, %d RANSAC; coarse σ %.1f mm, inlier %.1f mm, start σ "
      "%.1f mm, "
      "%d refined\n\n",
      members, static_cast<unsigned long long>(first), g.rotation_rings, g.max_rotation_deg,
      g.anchors, g.voxel_mm, g.feature_radius_mm, g.ransac_iterations, g.coarse_sigma_mm,
      g.inlier_mm, g.start_sigma_mm, g.refined);
  if (rows_out) {
    std::printf("| family | seed | half | member | coverage | scan points |");
    for (const GlobalStartMethod method : methods)
      std::printf(
          " %s: covered RMS mm | eps_o mm | s | best / runner-up score | runner-up moves curve mm "
          "| check |",
          registration::to_string(method));
    std::printf("\n|---|---|---|---|---|---|");
    for (std::size_t i = 0; i < methods.size(); ++i) std::printf("---|---|---|---|---|---|");
    std::printf("\n");
  }
  std::vector<Row> rows;
  for (const phantom::FamilyKind kind : kinds)
    for (const phantom::MemberSpec& s : members > 0
                                            ? phantom::partial_specs(members, first, kind)
                                            : std::vector<phantom::MemberSpec>{}) {  // 0: none
      if (only > 0 && s.seed != static_cast<std::uint64_t>(only)) continue;
      if (half >= 0 && s.held_out != (half == 1)) continue;
      const phantom::Member m = phantom::make_member(s);
      const fixture::AprioriModel model = perf::member_model(m);
      if (!dump.empty())
        perf::dump_member(std::filesystem::path(dump) / phantom::to_string(kind), m, model);
      Row row;
      row.held_out = s.held_out;
      for (const GlobalStartMethod method : methods) {
        fixture::UpdateOptions o = uo;
        o.dreg.global_start.method = method;
        row.runs[method] = run(m, model, m.scan, o);
      }
      if (rows_out) {
        std::printf("| %s | %llu | %s | %s | %.0f %% | %lld |", phantom::to_string(kind),
                    static_cast<unsigned long long>(s.seed), s.held_out ? "held out" : "tuning",
                    s.describe().c_str(), 100 * m.coverage, static_cast<long long>(m.scan.size()));
        for (const GlobalStartMethod method : methods) {
          const Run& x = row.runs[method];
          std::printf(
              " %.3f%s | %.3f | %.2f | %.3f / %.3f | %.2f | %s: res %.2f, in %.2f, rough %.2f, gap "
              "%.3f, shift %.1f; est %.2f / p95 %.2f |",
              x.covered_rms, x.catastrophic() ? " (!)" : "", x.eps_o, x.seconds, x.best_score,
              x.runner_score, x.runner_curve_mm, api::to_string(x.check.verdict),
              x.check.residual_mm, x.check.inlier_fraction, x.check.roughness_mm,
              x.check.runner_up.score_gap, x.check.runner_up.curve_shift_mm, x.est_rms, x.est_p95);
        }
        std::printf("\n");
        std::fflush(stdout);
      }
      rows.push_back(std::move(row));
    }
  std::printf(
      "\n| half | method | members | catastrophic | of them covered RMS > 5 mm | suspect of "
      "catastrophic | suspect of the rest (false alarms) | median covered RMS mm | median eps_o mm "
      "| worst eps_o mm | "
      "median update s | update time / %s's |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      registration::to_string(methods.front()));
  summary(rows, false, methods);
  summary(rows, true, methods);
  std::printf(
      "\n| half | method | confidence: Spearman, samples pooled | median of the members' | "
      "estimated RMS / true RMS, pooled |\n|---|---|---|---|---|\n");
  for (const Calibration& c : calibration)
    std::printf("| %s | %s | %.2f | %.2f | %.2f |\n", c.held ? "held out" : "tuning",
                registration::to_string(c.method), c.spearman_pooled, c.spearman_median,
                c.rms_ratio);
  if (blob > 0) blob_cases(blob, methods, g);
  if (rigid > 0) rigid_endings(rigid, first, kinds, methods, g);
  if (time5k > 0) time_5k(time5k, methods, uo);
  return 0;
}
