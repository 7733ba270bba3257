#pragma once
// Autonomous force-controlled exploration (section 3.3, Fig. 12a): travel above the raster's
// start, approach until contact under force control, then run the raster with the contact force
// held along the estimated normal n̂ (section 3.1), and lift off. The raster's reference advances
// at the scan speed times the governor's fraction (scan_governor.hpp; with it off, at constant
// speed as in the paper). While it approaches it fits the tissue's stiffness (slope of force
// against travel along the normal), so each recorded contact is put back at the unloaded
// surface: x = x_cont + n̂·f/k (the probe indents soft tissue by f/k, a bias the paper's points
// carry). Plan at configuration time; the cycle is real-time safe.

#include <cstdint>

#include "vfreg/robot/planning/raster.hpp"
#include "vfreg/robot/planning/scan_governor.hpp"
#include "vfreg/robot/teleop/signals.hpp"

namespace vfreg::robot {

struct ScanOptions {
  double force_N = 0.7;
  double travel_speed_m_s = 0.02;         // free motion to the start
  double travel_tolerance_m = 0.003;      // arrived there within this, a second after the reference
  double clearance_m = 0.01;              // travel this far above the highest tissue point
  double sample_spacing_m = 0.0005;       // record a contact each time the probe moved this far
  double settle_s = 0.3;                  // in contact and on force this long before the raster
  double force_band_N = 0.2;              // record only within this of the target force
  double stiffness_N_m = 0.0;             // tissue stiffness; 0: estimate it on the approach
  double fallback_stiffness_N_m = 500.0;  // when the estimate fails (too few samples)
  double floor_z_m = -1.0;                // never go below this (task z) hunting for contact
  double lift_m = 0.01;
  double indent_s = 1.0;         // on first contact the force rises to its target over this long
  // Descent speed added to the force loop's admittance until the first touch. Without it a
  // velocity loop with no integral (the stage's) balances the tissue's first ~0.13 N on a slope
  // and stalls just under the contact threshold, for minutes.
  double approach_speed_m_s = 0.002;
  double min_fit_r2 = 0.9;       // the stiffness fit is trusted above this R²
  ScanGovernorOptions governor;  // the raster reference's speed
  // Governed, the reference waits at each turn point of P_XY (a line's end, the plan's end) until
  // the probe is this close in the tangent plane, m (0: no wait), for arrive_s at most.
  double arrive_m = 0.0005;
  double arrive_s = 1.0;
};

enum class ScanPhase : std::uint8_t { idle, travel, approach, settle, raster, lift, done };

class ScanController {
 public:
  // The plan's XY is in the task frame; top_z_m: the highest tissue point (task z).
  ScanController(RasterPlan plan, double top_z_m, const ScanOptions& options = {});

  void start(const SlaveState& s, double t);  // from the current position
  // One TeleOp cycle. A contact to record, when there is one, goes to `sample` (returns true).
  SlaveCommand update(const SlaveState& s, double t, ContactSample* sample, bool* recorded);
  ScanPhase phase() const { return phase_; }
  bool done() const { return phase_ == ScanPhase::done; }
  double stiffness_N_m() const { return stiffness_; }  // estimated (or configured)
  bool stiffness_estimated() const { return estimated_; }
  double fit_r2() const { return fit_r2_; }
  // The approach reached floor_z without touching anything (no tissue under the plan's start):
  // the scan lifted off and ended there instead of waiting at the floor.
  bool missed_tissue() const { return missed_tissue_; }
  const RasterPlan& plan() const { return plan_; }
  // The raster phase's loop time so far (all of it once the scan has lifted off), s.
  double raster_s() const { return raster_s_; }
  double speed_fraction() const { return governor_.fraction(); }  // g of the last cycle
  // How far along the plan the reference is, in the plan's own (constant-speed) time: s / v_scan.
  double plan_time() const { return plan_t_; }

 private:
  void fit();
  SlaveCommand raster(const SlaveState& s, double t, ContactSample* sample, bool* recorded);
  RasterPlan plan_;
  double top_z_;
  ScanOptions o_;
  ScanPhase phase_ = ScanPhase::idle;
  Vec3 start_ = Vec3::Zero(), travel_from_ = Vec3::Zero(), last_sample_ = Vec3::Zero();
  double phase_t0_ = 0.0, settled_ = 0.0, travel_s_ = 0.0, touched_ = -1.0, floor_t_ = -1.0;
  bool missed_tissue_ = false;
  Vec3 normal_ = Vec3::UnitZ();
  bool have_sample_ = false;
  // Approach fit of f = s·d + c over d (travel along −z), f; the normal seen while settling.
  double sd_ = 0, sf_ = 0, sdd_ = 0, sdf_ = 0, sff_ = 0, fit_r2_ = 0;
  Vec3 normal_sum_ = Vec3::Zero();
  int n_ = 0;
  double stiffness_ = 0.0;
  bool estimated_ = false;
  // The raster's reference: plan time τ advanced by g·dt, i.e. s += g·v_scan·dt along P_XY.
  ScanGovernor governor_;
  // next_: the turn point the reference runs to; wait_t_: since when it waits there (< 0: not).
  double plan_t_ = 0.0, last_t_ = 0.0, raster_s_ = 0.0, wait_t_ = -1.0;
  Eigen::Index next_ = 1;
};

}  // namespace vfreg::robot
