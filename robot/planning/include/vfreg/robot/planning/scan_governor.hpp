#pragma once
// A speed governor for the raster of section 3.3 (Fig. 12a). The paper runs P_XY at constant
// speed; faster than the slave can follow (its MLC caps |ẋ_cmd|, the contact's friction and
// dynamics load it), the reference runs away from the probe and the probe cuts each line short.
// Here the reference advances along the path as s += v·dt with v = g·v_scan, g ∈ [g_min, 1]: full
// speed where the normal-force error |f_n − f_ref| and the tangential tracking error
// |Ω̄·(x_ref − x)| (eq. 1) are small, down to g_min where either reaches its tolerance. g moves
// toward that target at a bounded rate, so it does not chatter. Real-time safe: no allocation.

namespace vfreg::robot {

// The defaults were chosen on half of perf/scan_following.py's tissues, both slaves, 10 and
// 30 mm/s (perf/RESULTS.md, "Scan following").
struct ScanGovernorOptions {
  bool enabled = true;                  // false: constant speed, as in the paper
  double force_tolerance_N = 0.3;       // |f_n − f_ref| that alone brings g to g_min
  double tracking_tolerance_m = 0.002;  // tangential |x_ref − x| that alone brings g to g_min
  double min_fraction = 0.2;            // g_min: the slowest fraction of the scan speed
  double dead_band = 0.5;               // normalized error under which g* = 1, in [0, 1)
  double slow_down_rate_1_s = 4.0;      // g falls by at most this per second
  double speed_up_rate_1_s = 5.0;       // and rises by at most this per second
};

// Throws std::invalid_argument naming a field that is not finite or out of range (tolerances
// and rates > 0, min_fraction in (0, 1], dead_band in [0, 1)). Configuration time.
void validate(const ScanGovernorOptions& options);

// The fraction g* the errors call for, before the rate limit: with e = ‖(e_f/tol_f, e_x/tol_x)‖
// and u = (e − e_0)/(1 − e_0) clamped to [0, 1] (e_0 the dead band), g* = 1 − (1 − g_min)·S(u),
// S(u) = u²(3 − 2u) (flat at 0: noise does not slow the scan; flat at 1: g_min from there on).
// RT-safe.
double governor_target(double force_error_N, double tracking_error_m,
                       const ScanGovernorOptions& options);

class ScanGovernor {
 public:
  explicit ScanGovernor(const ScanGovernorOptions& options = {}) : o_(options) {}
  void reset(double fraction = 1.0) { g_ = fraction; }  // RT-safe
  // One cycle of length dt (s): g moves toward governor_target at the bounded rates; 1 when
  // disabled. Non-finite errors count as past tolerance. RT-safe.
  double update(double force_error_N, double tracking_error_m, double dt);
  double fraction() const { return g_; }
  const ScanGovernorOptions& options() const { return o_; }

 private:
  ScanGovernorOptions o_;
  double g_ = 1.0;
};

}  // namespace vfreg::robot
