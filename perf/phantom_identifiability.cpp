// How far apart two truths can lie that give every member of the phantom family the same data:
// a floor under any method's ε_o (eq. 5) there, whatever its prior.
//
// A member's bend droops the tissue by bend·((u − c)/half-length)² along an axis u, with its
// crease at c = 0 of the model frame (geometry/phantom/family.cpp). Moving the crease to c = a
// adds bend·(a² − 2a·u)/half-length²: a tilt and a lift, which a rigid motion all but undoes. So
// the alternative truth is the member with its crease at a, then the rigid motion δ that best
// returns its explored tissue onto the member's own (Kabsch over the explored model points), then
// the short move along the normal that lays it exactly on the member's deformed surface (the
// "correction", reported: it must stay small beside the family's pushes, 1–4 mm deep). Both
// truths then put the same tissue surface where the robot touched it, so the a-priori model, the
// laser scan, the digitized curve and the exploration are alike in distribution, and any
// estimate E of the curve has ε_o(E, C₀) + ε_o(E, C_a) ≥ the distance between the two truths'
// curves (a sample's distances to the two curves add up to at least the distance between its
// closest points on them). The floor is half that distance, the smaller of its two directions,
// for an estimate whose samples spread along the curve as the model's do: one of the two truths
// is missed by at least that much. Where the crease lies is a convention of the generator, not
// something the tissue shows.
//
// Beside the moved crease, a random search over the family's other deformations of the same
// tissue (the bend's size, axis and crease, the twist, each dent's place, width and depth) keeps
// the widest-apart truth whose correction stays within a tolerance (0.1 mm RMS unless set): a
// search, so its floor is a lower bound on the widest such truth, not the widest itself.
//
// The second family (family=lobes) folds one side about a hinge line instead of bending: there
// the hinge is what moves (LobesSpec::fold_offset_mm), and the search varies the fold's angle,
// axis, hinge and width, each press's place, support, depth and drag, and the stretch.
//
//   phantom_identifiability [members=24] [estimate=0|1] [shift=F] [search=N] [tolerance=MM]
//                           [family=dome|lobes]
//   (shift: the crease (the hinge) moved by ±F and ±F/2 of the organ's half-length, 0.5 unless set;
//    estimate: also run the section 4 pipeline on defaults and measure its curve against each
//    moved-crease truth, 1 unless set; search: tries per member, 1500 unless set)

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/phantom/family.hpp"

#include "family_runs.hpp"

using namespace vfreg;

namespace {

struct Alternative {
  double shift_mm = 0, tilt_deg = 0, correction_rms = 0, correction_max = 0;
  double floor_mm = 0;     // half the distance between the two truths' curves
  double estimate_mm = 0;  // the pipeline's curve against this truth (0 when not run)
};

// Points on the surface: `points` moved by `delta`, each onto its closest point of `surface`;
// `moved` gets how far each went.
geometry::Points lay_on(const geometry::MeshClosestPoint& surface, const geometry::Points& points,
                        const geometry::Similarity& delta, std::vector<double>* moved = nullptr) {
  geometry::Points out(points.rows(), 3);
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    const geometry::MeshPoint c = surface.closest(delta.apply(geometry::Vec3(points.row(i).transpose())));
    out.row(i) = c.point.transpose();
    if (moved) moved->push_back(c.distance);
  }
  return out;
}

// Every 10th sample of a dense curve (the truth's own is at 0.1 mm).
geometry::Points every_tenth(const geometry::Points& c) {
  geometry::Points out((c.rows() + 9) / 10, 3);
  for (Eigen::Index i = 0; i < out.rows(); ++i) out.row(i) = c.row(10 * i);
  return out;
}

double rms(const std::vector<double>& v) {
  double s = 0;
  for (const double x : v) s += x * x;
  return v.empty() ? 0.0 : std::sqrt(s / static_cast<double>(v.size()));
}

// Where the member's crease (dome) or fold's hinge (lobes) lies along its axis, and whether it has
// one: the bend or fold whose place the alternatives move.
double crease(const phantom::MemberSpec& s) {
  return s.kind == phantom::FamilyKind::lobes ? s.lobes.fold_offset_mm : s.bend_centre_mm;
}
bool creased(const phantom::MemberSpec& s) {
  return s.kind == phantom::FamilyKind::lobes ? s.lobes.fold_deg != 0.0 : s.bend_mm > 0.0;
}
phantom::MemberSpec crease_moved(phantom::MemberSpec s, double by_mm) {
  (s.kind == phantom::FamilyKind::lobes ? s.lobes.fold_offset_mm : s.bend_centre_mm) += by_mm;
  return s;
}

// What every alternative of a member is measured against, found once per member.
struct Truth {
  const phantom::Member& member;
  geometry::MeshClosestPoint surface;  // the deformed tissue
  geometry::Points explored;           // explored model points, every 1 mm of the model's (x, y)
  geometry::Points explored_there;     // where the member's deformation takes them
  geometry::Points curve_sparse;       // every 10th sample of the true curve

  explicit Truth(const phantom::Member& m) : member(m), surface(m.deformed_mesh()) {
    std::vector<geometry::Vec3> grid;
    for (double x = -m.spec.size_x_mm / 2; x <= m.spec.size_x_mm / 2; x += 1.0)
      for (double y = -m.spec.size_y_mm / 2; y <= m.spec.size_y_mm / 2; y += 1.0)
        if (m.explored(x, y)) grid.emplace_back(x, y, m.height(x, y));
    explored.resize(static_cast<Eigen::Index>(grid.size()), 3);
    for (std::size_t i = 0; i < grid.size(); ++i) explored.row(static_cast<Eigen::Index>(i)) = grid[i].transpose();
    explored_there = m.deform(explored);
    curve_sparse = every_tenth(m.curve_truth);
  }
};

// The truth of `spec` (another deformation of the member's tissue), moved back by the rigid motion
// that best returns its explored tissue and laid onto the member's deformed surface.
Alternative alternative(const Truth& truth, const phantom::MemberSpec& spec, const geometry::Points* estimate) {
  const phantom::Member& m = truth.member;
  const geometry::MeshClosestPoint& surface = truth.surface;
  Alternative a;
  a.shift_mm = crease(spec) - crease(m.spec);
  phantom::Member alt;  // its true map alone: Member::deform reads only the spec
  alt.spec = spec;
  const geometry::Points& here = truth.explored_there;
  const geometry::Points there = alt.deform(truth.explored);
  const Eigen::Matrix4d k = Eigen::umeyama(there.transpose(), here.transpose(), false);
  geometry::Similarity delta;
  delta.R = k.topLeftCorner<3, 3>();
  delta.t = k.topRightCorner<3, 1>();
  a.tilt_deg = Eigen::AngleAxisd(delta.R).angle() * 180.0 / M_PI;
  std::vector<double> moved;
  lay_on(surface, there, delta, &moved);
  a.correction_rms = rms(moved);
  a.correction_max = *std::max_element(moved.begin(), moved.end());
  const geometry::Points curve = lay_on(surface, alt.deform(m.curve_model), delta);
  const double there_to_here = fixture::curve_error(every_tenth(curve), m.curve_truth).rms;
  const double here_to_there = fixture::curve_error(truth.curve_sparse, curve).rms;
  a.floor_mm = 0.5 * std::min(there_to_here, here_to_there);
  if (estimate) a.estimate_mm = fixture::curve_error(*estimate, curve).rms;
  return a;
}

// One step of the search from `c`: each of its deformation's parameters moved by `step` (one
// distribution for the whole search, which keeps a drawn pair's second value), kept in the
// family's ranges (family.cpp for the first, detail::draw_lobes for the second) but for the
// crease and the hinge, which may lie anywhere within half the half-length of the centre (the
// first family keeps its crease at 0; draw_lobes puts the hinge within a quarter).
void perturb(phantom::MemberSpec& c, std::mt19937_64& rng, std::normal_distribution<double>& step,
             double hx, double hy) {
  if (c.kind == phantom::FamilyKind::lobes) {
    phantom::LobesSpec& l = c.lobes;
    if (l.fold_deg != 0.0) {
      l.fold_deg = std::clamp(l.fold_deg + 0.3 * step(rng), 2.0, 12.0);
      l.fold_axis_deg += 2.0 * step(rng);
      l.fold_offset_mm = std::clamp(l.fold_offset_mm + 2.0 * step(rng), -hx / 2, hx / 2);
      l.fold_width_mm = std::clamp(l.fold_width_mm + 0.5 * step(rng), 4.0, 12.0);
    }
    for (phantom::Press& p : l.presses) {
      p.x = std::clamp(p.x + step(rng), -0.7 * hx, 0.7 * hx);
      p.y = std::clamp(p.y + step(rng), -0.7 * hy, 0.7 * hy);
      p.radius_mm = std::clamp(p.radius_mm + step(rng), 12.0, 35.0);
      p.depth_mm = std::clamp(p.depth_mm + 0.2 * step(rng), 1.0, 4.0);
      p.drag_x_mm = std::clamp(p.drag_x_mm + 0.1 * step(rng), -1.0, 1.0);
      p.drag_y_mm = std::clamp(p.drag_y_mm + 0.1 * step(rng), -1.0, 1.0);
    }
    if (l.stretch != 0.0) {
      l.stretch = std::clamp(l.stretch + 0.001 * step(rng), 0.0, 0.015);
      l.stretch_axis_deg += 2.0 * step(rng);
    }
    return;
  }
  c.bend_mm = std::clamp(c.bend_mm + 0.3 * step(rng), 0.0, 8.0);
  c.bend_axis_deg = std::clamp(c.bend_axis_deg + 2.0 * step(rng), -30.0, 30.0);
  c.bend_centre_mm = std::clamp(c.bend_centre_mm + 2.0 * step(rng), -hx / 2, hx / 2);
  c.twist_deg = std::clamp(c.twist_deg + 0.5 * step(rng), -6.0, 6.0);
  for (phantom::Push& p : c.pushes) {
    p.x = std::clamp(p.x + step(rng), -0.7 * hx, 0.7 * hx);
    p.y = std::clamp(p.y + step(rng), -0.7 * hy, 0.7 * hy);
    p.width_mm = std::clamp(p.width_mm + step(rng), 10.0, 25.0);
    p.depth_mm = std::clamp(p.depth_mm + 0.2 * step(rng), 1.0, 4.0);
  }
}

// The widest-apart truth that a random search (a (1+1) evolution strategy from the member's own
// deformation) finds among the family's deformations — the bend's size, axis and crease, the
// twist, each dent's place, width and depth, in the family's ranges — whose laid-on correction
// stays within `tolerance_mm` RMS.
struct Searched {
  Alternative best;
  phantom::MemberSpec spec;
};
Searched search(const Truth& truth, int tries, double tolerance_mm) {
  const phantom::MemberSpec& s = truth.member.spec;
  std::mt19937_64 rng(s.seed * 7919 + 1);
  std::normal_distribution<double> step(0.0, 1.0);
  const double hx = s.size_x_mm / 2, hy = s.size_y_mm / 2;
  Searched out{Alternative{}, s};
  for (int t = 0; t < tries; ++t) {
    phantom::MemberSpec c = out.spec;
    perturb(c, rng, step, hx, hy);
    const Alternative a = alternative(truth, c, nullptr);
    if (a.correction_rms <= tolerance_mm && a.floor_mm > out.best.floor_mm) out = {a, c};
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int members = 24, tries = 1500;
  bool estimate = true;
  double shift = 0.5, tolerance = 0.1;
  phantom::FamilyKind kind = phantom::FamilyKind::dome;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    const std::string key = arg.substr(0, eq);
    const double v = eq == std::string::npos ? 0.0 : std::atof(arg.c_str() + eq + 1);
    if (key == "members") members = static_cast<int>(v);
    else if (key == "estimate") estimate = v != 0.0;
    else if (key == "shift") shift = v;
    else if (key == "search") tries = static_cast<int>(v);
    else if (key == "tolerance") tolerance = v;
    else if (key == "family" && eq != std::string::npos && perf::family_kind(arg.substr(eq + 1)))
      kind = *perf::family_kind(arg.substr(eq + 1));
    else {
      std::fprintf(stderr, "phantom_identifiability: unknown argument %s\n", arg.c_str());
      return 2;
    }
  }
  const std::vector<double> fractions = {-shift, -shift / 2, shift / 2, shift};
  const bool lobes = kind == phantom::FamilyKind::lobes;
  std::printf("phantom_identifiability: %d members of the %s family, the %s moved by ±%.2f and ±%.2f "
              "of the half-length; a search of %d tries within %.2f mm RMS of correction\n\n| seed | "
              "half | %s | eps_o of the pipeline | per shift: a mm, δ °, correction RMS / max mm, floor mm, "
              "pipeline against it mm | floor at ±%.2f | floor at ±%.2f | searched floor (correction "
              "RMS / max mm; %s moved by) |\n|---|---|---|---|---|---|---|---|\n",
              members, phantom::to_string(kind), lobes ? "hinge" : "crease", shift, shift / 2, tries,
              tolerance, lobes ? "fold °" : "bend mm", shift / 2, shift,
              lobes ? "fold °, hinge mm, stretch %" : "bend, crease, twist");
  // Per half: the floors at each size of shift (0 where nothing bends or folds), the searched
  // floor, the pipeline's ε_o and its distance to the nearest crease-moved truth.
  std::vector<double> small[2], large[2], searched[2], eps[2], best_alt[2];
  for (const phantom::MemberSpec& s : phantom::family_specs(members, 1, kind)) {
    const phantom::Member m = phantom::make_member(s);
    const int h = s.held_out ? 1 : 0;
    geometry::Points ours;
    double eps_o = 0;
    if (estimate) {
      ours = fixture::update_fixture(perf::member_model(m), m.scan, 1, fixture::UpdateOptions{}).curve;
      eps_o = fixture::curve_error(ours, m.curve_truth).rms;
      eps[h].push_back(eps_o);
    }
    const Truth truth(m);
    double f_small = 0, f_large = 0, nearest = eps_o;
    std::string cells = creased(s) ? "" : lobes ? "no fold" : "no bend";
    for (const double f : creased(s) ? fractions : std::vector<double>{}) {
      const phantom::MemberSpec moved = crease_moved(s, f * s.size_x_mm / 2);
      const Alternative a = alternative(truth, moved, estimate ? &ours : nullptr);
      char cell[160], against[32] = "";
      if (estimate) std::snprintf(against, sizeof against, ", %.3f", a.estimate_mm);
      std::snprintf(cell, sizeof cell, "%s%.0f: %.2f°, %.2f / %.2f, **%.3f**%s", cells.empty() ? "" : "; ",
                    a.shift_mm, a.tilt_deg, a.correction_rms, a.correction_max, a.floor_mm, against);
      cells += cell;
      double& f_here = std::abs(f) < shift ? f_small : f_large;
      f_here = std::max(f_here, a.floor_mm);
      if (estimate) nearest = std::min(nearest, a.estimate_mm);
    }
    const Searched found = search(truth, tries, tolerance);
    small[h].push_back(f_small), large[h].push_back(f_large), best_alt[h].push_back(nearest);
    searched[h].push_back(found.best.floor_mm);
    char moved_by[96];
    if (lobes)
      std::snprintf(moved_by, sizeof moved_by, "%+.2f°, %+.1f mm, %+.3f %%",
                    found.spec.lobes.fold_deg - s.lobes.fold_deg, crease(found.spec) - crease(s),
                    100 * (found.spec.lobes.stretch - s.lobes.stretch));
    else
      std::snprintf(moved_by, sizeof moved_by, "%+.2f mm, %+.1f mm, %+.2f°", found.spec.bend_mm - s.bend_mm,
                    crease(found.spec) - crease(s), found.spec.twist_deg - s.twist_deg);
    std::printf("| %llu | %s | %.2f | %.3f | %s | %.3f | %.3f | **%.3f** (%.2f / %.2f; %s) |\n",
                static_cast<unsigned long long>(s.seed), h ? "held out" : "tuning",
                lobes ? s.lobes.fold_deg : s.bend_mm, eps_o, cells.c_str(), f_small, f_large,
                found.best.floor_mm, found.best.correction_rms, found.best.correction_max, moved_by);
    std::fflush(stdout);
  }
  std::printf("\n| half | members | floor at ±%.2f: median / worst | floor at ±%.2f: median / worst | "
              "searched floor: median / worst | pipeline eps_o: median / worst | pipeline against the "
              "nearest crease-moved truth: median / worst |\n|---|---|---|---|---|---|---|\n",
              shift / 2, shift);
  const auto worst = [](const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); };
  for (const int h : {0, 1}) {
    if (small[h].empty()) continue;
    std::printf("| %s | %zu | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f | %.3f / %.3f |\n",
                h ? "held out" : "tuning", small[h].size(), perf::half_median(small[h]), worst(small[h]),
                perf::half_median(large[h]), worst(large[h]), perf::half_median(searched[h]), worst(searched[h]),
                perf::half_median(eps[h]), worst(eps[h]), perf::half_median(best_alt[h]), worst(best_alt[h]));
  }
  return 0;
}
