#include "adaptive_explore.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "vfreg/geometry/polyline.hpp"
#include "vfreg/robot/planning/explore_stop.hpp"
#include "vfreg/robot/planning/next_touch.hpp"
#include "vfreg/robot/planning/surface_below.hpp"
#include "vfreg/robot/safety/stop_signals.hpp"

namespace vfreg::robot::app {
namespace {

using V2 = Eigen::Vector2d;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The recorded contacts, task frame, thinned to about `spacing` (the planner's pose term counts
// contacts: 0.5 mm samples along a line would weigh it twice over).
geometry::PointSet thinned(const std::vector<ContactSample>& contacts, double spacing) {
  const std::vector<const ContactSample*> kept = thin_contacts(contacts, spacing);
  geometry::PointSet s;
  s.points.resize(static_cast<Eigen::Index>(kept.size()), 3);
  s.normals.resize(s.points.rows(), 3);
  for (Eigen::Index i = 0; i < s.points.rows(); ++i) {
    s.points.row(i) = kept[static_cast<std::size_t>(i)]->point.transpose();
    s.normals.row(i) = kept[static_cast<std::size_t>(i)]->normal.transpose();
  }
  return s;
}

// The seed without a coarse raster: two segments through the region's middle along its
// principal axes, end to end of the region. Before the first batch there is no version of the
// tissue here to plan on.
std::vector<std::pair<V2, V2>> seed_cross(const ExploreRegion& region) {
  const Points2& poly = region.polygon();
  const V2 c = poly.colwise().mean().transpose();
  const Eigen::MatrixX2d d = poly.rowwise() - c.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(d.transpose() * d);
  std::vector<std::pair<V2, V2>> out;
  for (int axis : {1, 0}) {  // the long axis first
    const V2 u = eig.eigenvectors().col(axis);
    auto reach = [&](double sign) {
      double t = 0.0;
      while (region.contains(c + sign * (t + 5e-4) * u) && t < 1.0) t += 5e-4;
      return V2(c + sign * t * u);
    };
    if (region.contains(c)) out.emplace_back(reach(-1.0), reach(1.0));
  }
  return out;
}

// The curve's error as the stop rule and the planner take it: per sample, its confidence or how
// far it moved since the previous version (the a-priori model's before the first batch),
// whichever is larger. An estimate still moving by more than it claims has not settled; the
// confidence of a version made from a few touches is the server's guess on those alone.
Eigen::VectorXd settled_error(const FixtureGeometry& now, const FixtureGeometry& before) {
  Eigen::VectorXd e = now.curve_error_m;
  const bool same = now.curve.rows() == before.curve.rows();
  for (Eigen::Index i = 0; i < e.size(); ++i) {
    const Vec3 p = now.curve.row(i).transpose();
    const double moved =
        same ? (p - before.curve.row(i).transpose()).norm()
             : geometry::closest_point_on_polyline(before.curve, p).distance;
    e[i] = std::max(e[i], moved);
  }
  return e;
}

constexpr double kSegment_m = 0.02;     // a planned touch's scan segment
constexpr double kClearance_m = 0.004;  // a touch's travel above the surface it expects

struct Touch {
  bool started = false, missed = false;
  double path_m = 0.0;
  int contacts = 0;
};

// How high a touch travels: kClearance above the highest surface the version predicts under its
// segment and under the straight path to it from the probe (off the version's mesh there is no
// tissue of the organ to meet); above the whole tissue, as the raster, where it predicts none.
// The version is a guess either way: the approach finds the surface under force control.
double travel_top_z(const FixtureGeometry* f, const RasterPlan& plan, const Vec3& probe,
                    double tissue_top_z) {
  if (!f) return tissue_top_z;
  SurfaceBelowOptions any_slope;
  any_slope.max_slope_deg = 90.0;
  double top = -std::numeric_limits<double>::infinity();
  const V2 a = probe.head<2>(), b = plan.at(0.0), c = plan.at(plan.duration());
  for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}})
    for (int k = 0; k <= 40; ++k)
      if (const auto m =
              surface_below(f->surface, p + (q - p) * (k / 40.0), tissue_top_z + 0.05, any_slope))
        top = std::max(top, m->point.z());
  return std::isfinite(top) ? std::min(tissue_top_z, top + kClearance_m) : tissue_top_z;
}

// One segment under force control, from wherever the probe is; until it has lifted off again,
// a fault, a signal or the loop-time cap.
Touch run_touch(Scene& s, const RasterPlan& plan, const FixtureGeometry* f, double cap_s) {
  RobotProcess& robot = s.robot;
  Touch t;
  const int serial = robot.status().scan_serial;
  const std::size_t before = s.out.contacts().size();
  ScanOptions so = robot.options().scan;
  so.lift_m = kClearance_m;
  const double top = travel_top_z(f, plan, robot.status().slave_p, robot.options().tissue_top_z_m);
  if (!robot.start_scan(std::make_unique<ScanController>(plan, top, so))) return t;
  const double asked = robot.loop_time();
  s.run_until(cap_s, [&] {
    const TeleOpStatus st = robot.status();
    if (st.scan_serial == serial) return s.faulted() || robot.loop_time() > asked + 0.5;
    return s.faulted() || (st.scan_phase == ScanPhase::done && st.behavior != Behavior::scan);
  });
  const TeleOpStatus st = robot.status();
  t.started = st.scan_serial > serial;
  t.missed = t.started && st.scan_missed_tissue;
  const std::vector<ContactSample>& k = s.out.contacts();
  t.contacts = static_cast<int>(k.size() - before);
  for (std::size_t i = before + 1; i < k.size(); ++i) t.path_m += (k[i].point - k[i - 1].point).norm();
  return t;
}

}  // namespace

void explore_adaptive(Scene& s) {
  const RobotConfig& c = s.c;
  RobotProcess& robot = s.robot;
  ServerLink& link = *s.link;
  const ExploreConfig& ec = c.exploration;
  const ExploreRegion region(robot.options().plan->polygon, 0.0);
  NextTouchOptions nto = c.slave == "psm" ? NextTouchOptions::psm() : NextTouchOptions::cartesian();
  nto.scan_speed_m_s = c.scan_speed_mm_s * 1e-3;
  nto.travel_speed_m_s = robot.options().scan.travel_speed_m_s;
  nto.segment_length_m = kSegment_m;
  const ExploreStop stop({.target_error_mm = ec.target_error_mm, .budget_s = ec.budget_s});
  const double t0 = robot.loop_time();
  const double cap = c.duration_s > 0.0 ? c.duration_s : t0 + ec.budget_s;
  double path_m = 0.0, server_s = 0.0, planning_s = 0.0, predicted = -1.0;
  int touches = 0, missed_in_a_row = 0, missed = 0, refused = 0;
  std::string stop_reason;
  nlohmann::json versions = nlohmann::json::array();
  int last_version = -1;
  // The version before the first batch: the a-priori model the link started on.
  const std::shared_ptr<const FixtureGeometry> apriori = robot.fixtures().current_shared();
  std::shared_ptr<const FixtureGeometry> latest;  // the newest provisional one, error settled

  std::vector<RasterPlan> seeds;
  if (ec.seed_spacing_mm > 0.0) {  // one coarse raster over the region: one approach, one lift
    geometry::Points refs = geometry::Points::Zero(region.polygon().rows(), 3);
    refs.leftCols(2) = region.polygon();
    seeds.push_back(plan_raster(refs, {.line_spacing_m = ec.seed_spacing_mm * 1e-3,
                                       .speed_m_s = nto.scan_speed_m_s}));
  } else {
    for (const auto& [a, b] : seed_cross(region))
      seeds.push_back(plan_segment(a, b, nto.scan_speed_m_s, region.polygon()));
  }
  std::size_t next_seed = 0;
  while (true) {
    if (s.faulted() || stop_signal() != 0) {
      stop_reason = s.faulted() ? "fault" : "signal";
      break;
    }
    const double elapsed = robot.loop_time() - t0;
    std::optional<RasterPlan> plan;
    if (next_seed < seeds.size()) {
      plan = seeds[next_seed++];
    } else {
      if (!latest || latest->curve_error_m.size() == 0) {
        stop_reason = "no_version";  // the server gave no provisional version to plan on
        spdlog::error("explore adaptive: no provisional version with a confidence to plan on");
        break;
      }
      const auto p0 = Clock::now();
      TouchState state{thinned(s.out.contacts(), nto.contact_spacing_m), robot.status().slave_p};
      const NextTouch nt = plan_next_touch(*latest, region, state, nto);
      planning_s += since(p0);
      const StopDecision d = stop.decide(elapsed, latest->curve_error_m, nt.max_gain_m2);
      predicted = d.predicted_error_mm;
      if (d.stop()) {
        stop_reason = std::string(to_string(d.reason));
        break;
      }
      if (!nt.best || missed_in_a_row >= 3) {
        stop_reason = std::string(to_string(ExploreStopReason::region_exhausted));
        break;
      }
      if (elapsed + nt.best->seconds() > ec.budget_s) {  // a touch the budget cannot finish
        stop_reason = std::string(to_string(ExploreStopReason::budget));
        break;
      }
      plan = plan_segment(nt.best->start_xy_m, nt.best->end_xy_m, nto.scan_speed_m_s,
                          region.polygon());
    }
    const Touch t = run_touch(s, *plan, latest.get(), std::min(cap, t0 + ec.budget_s));
    if (!t.started) {
      if (++refused >= 3 || s.faulted()) {
        stop_reason = s.faulted() ? "fault" : "refused";
        break;
      }
      continue;
    }
    ++touches;
    path_m += t.path_m;
    missed_in_a_row = t.missed ? missed_in_a_row + 1 : 0;
    missed += t.missed ? 1 : 0;
    if (robot.loop_time() - t0 >= ec.budget_s) {
      stop_reason = std::string(to_string(ExploreStopReason::budget));
      break;
    }
    if (t.contacts == 0 || s.out.contacts().size() < 10) continue;  // nothing new to register
    // The contacts so far as a provisional batch (item 1); the server warm-starts it from the
    // previous batch's version.
    link.upload(s.scan_set(ec.upload_spacing_mm), {.provisional = true});
    s.await_external(c.update_timeout_s, [&] {
      const ServerLink::Upload u = link.upload_state();
      return s.faulted() || u == ServerLink::Upload::done || u == ServerLink::Upload::failed;
    });
    if (link.upload_state() == ServerLink::Upload::done) {
      server_s += link.update_seconds();
    } else {
      spdlog::warn("explore adaptive: provisional batch not made ({}); planning on version {}",
                   link.upload_error(), last_version);
    }
    const ServerLink::Provisional pv = link.provisional();
    if (pv.geometry && pv.geometry->version != last_version && pv.geometry->curve_error_m.size() &&
        pv.geometry->curve_error_m.size() == pv.geometry->curve.rows()) {
      last_version = pv.geometry->version;
      // The planner's and the stop rule's copy, its error settled against the one before.
      auto g = std::make_shared<FixtureGeometry>(*pv.geometry);
      g->curve_error_m =
          settled_error(*pv.geometry, latest ? *latest : apriori ? *apriori : *pv.geometry);
      nlohmann::json row = provisional_row(s, pv, t0);
      row["settled_error_mm"] = predicted_error_mm(g->curve_error_m);
      versions.push_back(row);
      latest = std::move(g);
    }
  }
  // Touches lift only kClearance above the surface they expect: up to the raster's safe height
  // over the whole tissue before anything else moves the probe across it.
  const Vec3 p = robot.status().slave_p;
  const Vec3 safe(p.x(), p.y(),
                  std::max(p.z(), robot.options().tissue_top_z_m + robot.options().scan.clearance_m));
  if (!s.faulted() && stop_signal() == 0 && robot.send({Command::Kind::hold_at, Behavior::hold, safe})) {
    const double until = robot.loop_time() + 10.0;
    s.run_until(cap, [&] {
      return s.faulted() || (robot.status().slave_p - safe).norm() < 1e-3 || robot.loop_time() > until;
    });
  }
  spdlog::info("explore adaptive: {} touches, {} contacts, {:.1f} s, stop: {}", touches,
               s.out.contacts().size(), robot.loop_time() - t0, stop_reason);
  nlohmann::json& e = s.report["explore"];
  e["method"] = "adaptive";
  e["seconds"] = robot.loop_time() - t0;
  e["path_mm"] = path_m * 1e3;
  e["predicted_error_mm"] = predicted;
  e["stop_reason"] = stop_reason;
  e["touches"] = touches;
  e["missed_touches"] = missed;
  e["target_error_mm"] = ec.target_error_mm;
  e["budget_s"] = ec.budget_s;
  e["server_s"] = server_s;    // wall time of the provisional updates (loop time stood still on
                               // the simulated clock)
  e["planning_s"] = planning_s;  // wall time choosing touches
  e["provisional"] = versions;
  e["completed"] = stop_reason == "target" || stop_reason == "budget" ||
                   stop_reason == "region_exhausted";
}

}  // namespace vfreg::robot::app
