#include "vfreg/robot/teleop/scan.hpp"

#include <algorithm>
#include <cmath>

namespace vfreg::robot {

ScanController::ScanController(RasterPlan plan, double top_z_m, const ScanOptions& o)
    : plan_(std::move(plan)),
      top_z_(top_z_m),
      o_(o),
      stiffness_(o.stiffness_N_m),
      governor_(o.governor) {
  validate(o.governor);
}

void ScanController::start(const SlaveState& s, double t) {
  const Eigen::Vector2d xy = plan_.at(0.0);
  start_ = Vec3(xy.x(), xy.y(), top_z_ + o_.clearance_m);
  travel_from_ = s.p;
  travel_s_ = (start_ - travel_from_).norm() / o_.travel_speed_m_s;
  phase_ = ScanPhase::travel;
  phase_t0_ = t;
  sd_ = sf_ = sdd_ = sdf_ = sff_ = 0.0;
  n_ = 0;
  normal_sum_ = Vec3::Zero();
  have_sample_ = false;
  touched_ = -1.0;
  floor_t_ = -1.0;
  missed_tissue_ = false;
  governor_.reset(o_.governor.min_fraction);  // from standstill: the reference speeds up
  plan_t_ = raster_s_ = 0.0;
  wait_t_ = -1.0;
  next_ = 1;
}

void ScanController::fit() {
  if (o_.stiffness_N_m > 0.0) return;  // configured
  const double den = n_ * sdd_ - sd_ * sd_;
  const double k = n_ >= 10 && den > 0.0 ? (n_ * sdf_ - sd_ * sf_) / den : 0.0;
  // A line that explains the samples (R² ≥ 0.9); otherwise the configured fallback.
  const double var_f = n_ * sff_ - sf_ * sf_;
  const double r2 =
      var_f > 0.0 && den > 0.0 ? std::pow(n_ * sdf_ - sd_ * sf_, 2) / (den * var_f) : 0.0;
  fit_r2_ = r2;
  // Pressed down z by Δz onto a surface whose normal has z component n_z, the probe indents
  // δ = n_z·Δz along the normal: k = (df/dz) / n_z (n̂ averaged over the settle).
  const double n_z = normal_sum_.squaredNorm() > 0.0 ? normal_sum_.normalized().z() : 1.0;
  const double k_n = n_z > 0.5 ? k / n_z : 0.0;  // steeper than 60°: no trustworthy fit
  estimated_ = k_n > 0.0 && std::isfinite(k_n) && r2 >= o_.min_fit_r2;
  stiffness_ = estimated_ ? k_n : o_.fallback_stiffness_N_m;
}

SlaveCommand ScanController::update(const SlaveState& s, double t, ContactSample* sample,
                                    bool* recorded) {
  *recorded = false;
  SlaveCommand c;
  c.x_des = s.p;
  const double tau = t - phase_t0_;
  const ContactEstimate& e = s.contact;
  switch (phase_) {
    case ScanPhase::idle:
    case ScanPhase::done:
      return c;
    case ScanPhase::travel: {
      const double a = travel_s_ > 0.0 ? std::min(1.0, tau / travel_s_) : 1.0;
      c.x_des = travel_from_ + a * (start_ - travel_from_);
      c.x_dot_ff = a < 1.0 ? Vec3((start_ - travel_from_) / travel_s_) : Vec3::Zero();
      // Arrived; or, a second after the reference did, near enough: a PSM near its workspace's
      // edge settles a millimetre off its goal, and would wait there for ever.
      const double off = (s.p - start_).norm();
      if (a >= 1.0 && (off < 1e-3 || (off < o_.travel_tolerance_m && tau > travel_s_ + 1.0))) {
        phase_ = ScanPhase::approach;
        phase_t0_ = t;
      }
      return c;
    }
    case ScanPhase::approach:
    case ScanPhase::settle: {
      c.x_des = Vec3(start_.x(), start_.y(), s.p.z());
      c.n = Vec3::UnitZ();  // press down the task z until the force holds (admittance approach)
      c.force_N = o_.force_N;
      // Once touching, the force target rises slowly (a small indentation probe), so the
      // indentation follows the force quasi-statically while the stiffness is fitted.
      if (e.in_contact && touched_ < 0.0) touched_ = t;
      if (touched_ < 0.0) c.x_dot_ff = Vec3(0.0, 0.0, -o_.approach_speed_m_s);
      if (touched_ >= 0.0)
        c.force_N = std::min(o_.force_N, 0.15 + (o_.force_N - 0.15) * (t - touched_) / o_.indent_s);
      const double f = s.force.norm();
      // Fit while the probe follows the ramp (not while an impact's overshoot relaxes): force
      // against the travel down z, the direction it is driven in; fit() turns the slope into a
      // stiffness along the normal.
      if (phase_ == ScanPhase::approach && e.in_contact && f > 0.15 && f < o_.force_N - 0.05 &&
          c.force_N > f - 0.02) {
        const double d = -s.p.z();
        sd_ += d, sf_ += f, sdd_ += d * d, sdf_ += d * f, sff_ += f * f, ++n_;
      }
      if (phase_ == ScanPhase::settle && e.in_contact) normal_sum_ += e.normal;
      if (phase_ == ScanPhase::approach && e.in_contact && std::abs(f - o_.force_N) < 0.05) {
        phase_ = ScanPhase::settle;
        settled_ = t;
      }
      if (s.p.z() < o_.floor_z_m) {  // no tissue where it should be: stop hunting
        c.n = Vec3::Zero();
        c.x_dot_ff = Vec3::Zero();  // held at the floor, not pushed past it
        c.x_des.z() = o_.floor_z_m;
        if (floor_t_ < 0.0) floor_t_ = t;
        if (touched_ < 0.0 && t - floor_t_ > 1.0) {  // a second at the floor, nothing touched
          missed_tissue_ = true;
          phase_ = ScanPhase::lift;
          phase_t0_ = t;
          start_ = s.p + Vec3(0.0, 0.0, o_.lift_m);
          return c;
        }
      }
      if (phase_ == ScanPhase::settle && t - settled_ > o_.settle_s) {
        fit();
        phase_ = ScanPhase::raster;
        phase_t0_ = last_t_ = t;
      }
      return c;
    }
    case ScanPhase::raster:
      return raster(s, t, sample, recorded);
    case ScanPhase::lift:
      c.x_des = start_;
      if ((s.p - start_).norm() < 1e-3 || tau > 3.0) phase_ = ScanPhase::done;
      return c;
  }
  return c;
}

SlaveCommand ScanController::raster(const SlaveState& s, double t, ContactSample* sample,
                                    bool* recorded) {
  SlaveCommand c;
  const ContactEstimate& e = s.contact;
  const double dt = std::clamp(t - last_t_, 0.0, 0.05);  // a stalled cycle does not leap ahead
  last_t_ = t;
  raster_s_ = t - phase_t0_;
  if (e.in_contact && e.normal.squaredNorm() > 0.5) normal_ = e.normal;
  // The probe's errors against the reference it was last given: the normal force, and the
  // position in the tangent plane (Ω̄ of eq. 1; Z is the force loop's). Out of contact the force
  // error is the whole target: the reference waits while the probe looks for the surface.
  const Eigen::Vector2d xy_ref = plan_.at(plan_t_);
  const Vec3 dx(xy_ref.x() - s.p.x(), xy_ref.y() - s.p.y(), 0.0);
  const double tracking = (dx - normal_ * normal_.dot(dx)).norm();
  const double force = e.in_contact ? e.force_N - o_.force_N : o_.force_N;
  const double g = governor_.update(force, tracking, dt);
  bool end = false;
  if (!o_.governor.enabled) {
    plan_t_ = t - phase_t0_;  // the paper's constant speed: τ = t − t_0
    end = plan_t_ > plan_.duration();
  } else if (wait_t_ >= 0.0) {  // at a turn point: on once the probe is there too
    if (tracking <= o_.arrive_m || t - wait_t_ >= o_.arrive_s) {
      wait_t_ = -1.0;
      governor_.reset(o_.governor.min_fraction);  // off again from standstill, not a step
      end = next_ + 1 >= plan_.times.size();
      next_ = std::min<Eigen::Index>(next_ + 1, plan_.times.size() - 1);
    }
  } else {
    plan_t_ += g * dt;  // s += g·v_scan·dt
    const double corner = next_ < plan_.times.size() ? plan_.times[next_] : plan_.duration();
    if (plan_t_ >= corner) {
      plan_t_ = corner;
      wait_t_ = t;
      if (!(o_.arrive_m > 0.0)) wait_t_ = t - o_.arrive_s;  // no wait: on at the next cycle
    }
  }
  const bool waiting = o_.governor.enabled && wait_t_ >= 0.0;
  const Eigen::Vector2d xy = plan_.at(plan_t_);
  const Eigen::Vector2d v =
      waiting ? Eigen::Vector2d::Zero() : Eigen::Vector2d(g * plan_.velocity(plan_t_));
  c.x_des = Vec3(xy.x(), xy.y(), s.p.z());  // Z from the robot (section 3.3)
  c.x_dot_ff = Vec3(v.x(), v.y(), 0.0);
  c.motion_dir = c.x_dot_ff;
  c.n = normal_;
  c.force_N = o_.force_N;
  if (s.p.z() < o_.floor_z_m) {
    c.n = Vec3::Zero();
    c.x_des.z() = o_.floor_z_m;
  }
  if (e.in_contact && std::abs(e.force_N - o_.force_N) < o_.force_band_N &&
      (!have_sample_ || (e.point - last_sample_).norm() >= o_.sample_spacing_m)) {
    sample->normal = e.normal;
    sample->point = e.point + e.normal * (e.force_N / stiffness_);  // back to unloaded
    sample->force_N = e.force_N;
    sample->time = t;
    last_sample_ = e.point;
    have_sample_ = true;
    *recorded = true;
  }
  if (end) {
    phase_ = ScanPhase::lift;
    phase_t0_ = t;
    start_ = s.p + Vec3(0.0, 0.0, o_.lift_m);
  }
  return c;
}

}  // namespace vfreg::robot
