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
// A touch is given this many times its scan at constant speed (the governor slows it where the
// errors grow), and kTouchBoundS more (travel, approach, settle, lift), before it is taken to
// have stalled.
constexpr double kTouchBoundFactor = 3.0;
constexpr double kTouchBoundS = 30.0;

struct Touch {
  bool started = false, missed = false;
  bool stalled = false;  // not done within its own time bound: stopped and lifted
  double path_m = 0.0;
  int contacts = 0;
};

// The highest surface the version predicts under a touch's segment and under the straight path to
// it from the probe (off the version's mesh there is no tissue of the organ to meet), or none
// where it predicts none there.
std::optional<double> predicted_top_z(const FixtureGeometry& f, const RasterPlan& plan,
                                      const Vec3& probe, double tissue_top_z) {
  SurfaceBelowOptions any_slope;
  any_slope.max_slope_deg = 90.0;
  double top = -std::numeric_limits<double>::infinity();
  const V2 a = probe.head<2>(), b = plan.at(0.0), c = plan.at(plan.duration());
  for (const auto& [p, q] : {std::pair{a, b}, std::pair{b, c}})
    for (int k = 0; k <= 40; ++k)
      if (const auto m =
              surface_below(f.surface, p + (q - p) * (k / 40.0), tissue_top_z + 0.05, any_slope))
        top = std::max(top, m->point.z());
  if (!std::isfinite(top)) return std::nullopt;
  return top;
}

class AdaptiveExploration {
 public:
  explicit AdaptiveExploration(Scene& s)
      : s_(s),
        robot_(s.robot),
        link_(*s.link),
        ec_(s.c.exploration),
        region_(s.robot.options().plan->polygon, 0.0),
        stop_({.target_error_mm = ec_.target_error_mm, .budget_s = ec_.budget_s}),
        apriori_(s.robot.fixtures().current_shared()),
        t0_(s.robot.loop_time()) {
    nto_ = s.c.slave == "psm" ? NextTouchOptions::psm() : NextTouchOptions::cartesian();
    nto_.scan_speed_m_s = s.c.scan_speed_mm_s * 1e-3;
    nto_.travel_speed_m_s = robot_.options().scan.travel_speed_m_s;
    nto_.segment_length_m = kSegment_m;
    if (ec_.seed_spacing_mm > 0.0) {  // one coarse raster over the region: one approach, one lift
      geometry::Points refs = geometry::Points::Zero(region_.polygon().rows(), 3);
      refs.leftCols(2) = region_.polygon();
      seeds_.push_back(plan_raster(refs, {.line_spacing_m = ec_.seed_spacing_mm * 1e-3,
                                          .speed_m_s = nto_.scan_speed_m_s}));
    } else {
      for (const auto& [a, b] : seed_cross(region_))
        seeds_.push_back(plan_segment(a, b, nto_.scan_speed_m_s, region_.polygon()));
    }
  }

  void run() {
    while (stop_reason_.empty()) {
      if (s_.faulted() || stop_signal() != 0) {
        stop_reason_ = s_.faulted() ? "fault" : "signal";
        break;
      }
      std::optional<RasterPlan> plan = next_plan();
      if (!plan) break;  // stop_reason_ says why
      const Touch t = run_touch(*plan);
      if (!t.started) {
        if (++refused_ >= kTries) stop_reason_ = "refused";  // start_scan refused them all
        continue;
      }
      ++touches_;
      path_m_ += t.path_m;
      // A touch that found nothing (no tissue, no contact, or stalled) counts towards giving up;
      // the next plan, on the same version and contacts, would likely choose it again.
      const bool nothing = t.missed || t.stalled || t.contacts == 0;
      missed_in_a_row_ = nothing ? missed_in_a_row_ + 1 : 0;
      missed_ += t.missed ? 1 : 0;
      stalled_ += t.stalled ? 1 : 0;
      if (elapsed() >= ec_.budget_s) {
        stop_reason_ = std::string(to_string(ExploreStopReason::budget));
        break;
      }
      if (t.contacts >= kMinNewContacts && s_.out.contacts().size() >= 10) send_batch();
    }
    seconds_ = elapsed();
    if (latest_) predicted_ = predicted_error_mm(latest_->curve_error_m);  // at the stop
    lift_to_safe_height();
    report();
  }

 private:
  double elapsed() const { return robot_.loop_time() - t0_; }

  // The next touch: a seed, or the planner's choice on the latest version, or none (and why).
  std::optional<RasterPlan> next_plan() {
    if (next_seed_ < seeds_.size()) return seeds_[next_seed_++];
    if (!latest_) {
      stop_reason_ = "no_version";  // the server made no provisional version to plan on
      spdlog::error("explore adaptive: no provisional version with a confidence to plan on");
      return std::nullopt;
    }
    const auto p0 = Clock::now();
    // Thinned: the pose term counts contacts, and 0.5 mm samples along a line would weigh it
    // twice over.
    TouchState state{s_.contact_set(nto_.contact_spacing_m), robot_.status().slave_p};
    const NextTouch nt = plan_next_touch(*latest_, region_, state, nto_);
    planning_s_ += since(p0);
    const StopDecision d = stop_.decide(elapsed(), latest_->curve_error_m, nt.max_gain_m2);
    // A suspect version's error is not evidence enough to stop on: the data do not pin it.
    if (d.stop() && !(d.reason == ExploreStopReason::target && latest_suspect_)) {
      stop_reason_ = std::string(to_string(d.reason));
      return std::nullopt;
    }
    if (missed_in_a_row_ >= kTries) {
      stop_reason_ = "touches_found_nothing";
      return std::nullopt;
    }
    if (!nt.best) {
      stop_reason_ = std::string(to_string(ExploreStopReason::region_exhausted));
      return std::nullopt;
    }
    if (elapsed() + nt.best->seconds() > ec_.budget_s) {  // the best touch would not finish
      stop_reason_ = std::string(to_string(ExploreStopReason::budget));
      return std::nullopt;
    }
    return plan_segment(nt.best->start_xy_m, nt.best->end_xy_m, nto_.scan_speed_m_s,
                        region_.polygon());
  }

  // Moves the probe to `p` in free space and waits, at most `limit_s` of loop time (its own
  // bound: not the budget's cap, which may have passed). False if it did not get there.
  bool hold_at(const Vec3& p, double limit_s) {
    if (s_.faulted() || stop_signal() != 0) return false;
    if (!robot_.send({Command::Kind::hold_at, Behavior::hold, p})) return false;
    const double until = robot_.loop_time() + limit_s;
    s_.run_until(0.0, [&] {
      return s_.faulted() || (robot_.status().slave_p - p).norm() < kArrive_m ||
             robot_.loop_time() > until;
    });
    return (robot_.status().slave_p - p).norm() < kArrive_m;
  }

  // The height a touch travels at, above the highest surface its version predicts on the way
  // (predicted_top_z) by kClearance and the version's own p95 error: above the whole tissue, as
  // the raster, without a version, with a suspect one, or where it predicts no surface.
  double travel_z(const RasterPlan& plan) const {
    const double tissue_top = robot_.options().tissue_top_z_m;
    const double whole = tissue_top + robot_.options().scan.clearance_m;
    if (!latest_ || latest_suspect_) return whole;
    const auto top = predicted_top_z(*latest_, plan, robot_.status().slave_p, tissue_top);
    if (!top) return whole;
    const double margin = kClearance_m + std::min(predicted_error_mm(latest_->curve_error_m) * 1e-3,
                                                  robot_.options().scan.clearance_m);
    return std::min(whole, *top + margin);
  }

  // One touch under force control. First straight up to its travel height (the scan's travel
  // is a straight line from where the probe is: from low over the tissue it could cut through a
  // ridge), then the ScanController's travel, approach, segment and lift. Until it has lifted off
  // again, a fault, a signal, the budget's cap, or its own bound: a touch not done by then (an
  // approach that never reaches its force, a wait at a turn point) is stopped, lifted straight up
  // and reported stalled, instead of holding the exploration until its budget ends.
  Touch run_touch(const RasterPlan& plan) {
    Touch t;
    const double z = travel_z(plan);
    ScanOptions so = robot_.options().scan;
    so.lift_m = kClearance_m;
    so.clearance_m = 0.0;  // the travel height is z itself
    const Vec3 p = robot_.status().slave_p;
    if (p.z() < z - kArrive_m) hold_at(Vec3(p.x(), p.y(), z), kMoveLimitS);
    const int serial = robot_.status().scan_serial;
    const std::size_t before = s_.out.contacts().size();
    if (!robot_.start_scan(std::make_unique<ScanController>(plan, z, so))) return t;
    const double asked = robot_.loop_time();
    const double bound = asked + kTouchBoundFactor * plan.duration() + kTouchBoundS;
    s_.run_until(std::min(t0_ + ec_.budget_s, bound), [&] {
      const TeleOpStatus st = robot_.status();
      if (st.scan_serial == serial) return s_.faulted() || robot_.loop_time() > asked + kTakeS;
      return s_.faulted() || (st.scan_phase == ScanPhase::done && st.behavior != Behavior::scan);
    });
    const TeleOpStatus st = robot_.status();
    t.started = st.scan_serial > serial;
    if (t.started && st.behavior == Behavior::scan && robot_.loop_time() >= bound) {
      t.stalled = true;
      spdlog::warn("explore adaptive: a touch was not done in {:.0f} s (scan phase {}); lifting off",
                   bound - asked, static_cast<int>(st.scan_phase));
      hold_at(st.slave_p + Vec3(0.0, 0.0, kClearance_m), kMoveLimitS);
    }
    t.missed = t.started && st.scan_missed_tissue;
    const std::vector<ContactSample>& k = s_.out.contacts();
    t.contacts = static_cast<int>(k.size() - before);
    for (std::size_t i = before + 1; i < k.size(); ++i) t.path_m += (k[i].point - k[i - 1].point).norm();
    return t;
  }

  // The contacts so far as a provisional batch (item 1); the server warm-starts it from the
  // previous batch's version. Loop time stands still meanwhile on the simulated clock.
  void send_batch() {
    if (link_.upload_state() == ServerLink::Upload::running) return;  // an earlier one timed out
    link_.upload(s_.scan_set(ec_.upload_spacing_mm), {.provisional = true});
    s_.await_external(s_.c.update_timeout_s, [&] {
      const ServerLink::Upload u = link_.upload_state();
      return s_.faulted() || u == ServerLink::Upload::done || u == ServerLink::Upload::failed;
    });
    if (link_.upload_state() != ServerLink::Upload::done) {
      spdlog::warn("explore adaptive: provisional batch not made ({}); planning on version {}",
                   link_.upload_error(), latest_ ? latest_->version : -1);
      return;
    }
    server_s_ += link_.update_seconds();
    const ServerLink::Provisional pv = link_.provisional();
    const FixtureGeometry* g = pv.geometry.get();
    if (!g || (latest_ && g->version <= latest_->version) || g->curve_error_m.size() == 0 ||
        g->curve_error_m.size() != g->curve.rows())
      return;
    // The planner's and the stop rule's copy, its error settled against the one before.
    auto settled = std::make_shared<FixtureGeometry>(*g);
    settled->curve_error_m = settled_error(*g, latest_ ? *latest_ : apriori_ ? *apriori_ : *g);
    nlohmann::json row = provisional_row(s_, pv, t0_);
    row["settled_error_mm"] = predicted_error_mm(settled->curve_error_m);
    versions_.push_back(row);
    latest_ = std::move(settled);
    latest_suspect_ = pv.fit_check.suspect();
  }

  // Touches lift only kClearance above the surface they expect: up to the raster's safe height
  // over the whole tissue, straight up, before anything else moves the probe across it.
  void lift_to_safe_height() {
    const Vec3 p = robot_.status().slave_p;
    const double z = robot_.options().tissue_top_z_m + robot_.options().scan.clearance_m;
    if (p.z() < z - kArrive_m && !hold_at(Vec3(p.x(), p.y(), z), kMoveLimitS))
      spdlog::error("explore adaptive: the probe did not reach the safe height above the tissue");
  }

  void report() const {
    spdlog::info("explore adaptive: {} touches, {} contacts, {:.1f} s, stop: {}", touches_,
                 s_.out.contacts().size(), seconds_, stop_reason_);
    nlohmann::json& e = s_.report["explore"];
    e["method"] = "adaptive";
    e["seconds"] = seconds_;  // to the stop, before the lift to the safe height
    e["path_mm"] = path_m_ * 1e3;
    e["predicted_error_mm"] = predicted_;  // the latest version's settled p95 at the stop
    e["stop_reason"] = stop_reason_;
    e["touches"] = touches_;
    e["missed_touches"] = missed_;
    e["stalled_touches"] = stalled_;
    e["target_error_mm"] = ec_.target_error_mm;
    e["budget_s"] = ec_.budget_s;
    e["server_s"] = server_s_;      // wall time of the provisional updates (loop time stood
                                    // still on the simulated clock)
    e["planning_s"] = planning_s_;  // wall time choosing touches
    e["provisional"] = versions_;
    e["completed"] = stop_reason_ == "target" || stop_reason_ == "budget" ||
                     stop_reason_ == "region_exhausted";
  }

  static constexpr int kTries = 3;            // refused starts, or touches finding nothing
  static constexpr int kMinNewContacts = 5;   // a touch adding fewer sends no batch
  static constexpr double kArrive_m = 1e-3;   // free-space moves: there within this
  static constexpr double kMoveLimitS = 10.0; // and within this much loop time
  static constexpr double kTakeS = 0.5;       // TeleOp takes a started scan within this

  Scene& s_;
  RobotProcess& robot_;
  ServerLink& link_;
  const ExploreConfig& ec_;
  ExploreRegion region_;
  NextTouchOptions nto_;
  ExploreStop stop_;
  std::vector<RasterPlan> seeds_;
  std::size_t next_seed_ = 0;
  // The version before the first batch: the a-priori model the link started on.
  std::shared_ptr<const FixtureGeometry> apriori_;
  std::shared_ptr<const FixtureGeometry> latest_;  // the newest provisional one, error settled
  bool latest_suspect_ = false;
  double t0_ = 0.0, seconds_ = 0.0, path_m_ = 0.0, server_s_ = 0.0, planning_s_ = 0.0;
  double predicted_ = -1.0;
  int touches_ = 0, missed_in_a_row_ = 0, missed_ = 0, stalled_ = 0, refused_ = 0;
  std::string stop_reason_;
  nlohmann::json versions_ = nlohmann::json::array();
};

}  // namespace

void explore_adaptive(Scene& s) {
  AdaptiveExploration(s).run();
}

}  // namespace vfreg::robot::app
