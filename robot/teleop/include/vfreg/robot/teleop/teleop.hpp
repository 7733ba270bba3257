#pragma once
// The TeleOp component (section 2, Fig. 3) at 500 Hz: it combines the master's state, the
// slave's state and the current fixture into commands for both, in one of the behaviours —
// hold; position following (motion scaling, clutch); model-mediated VF teleoperation (the
// surface- and curve-following VFs on the master through servo_ci, the hybrid force/motion law
// on the slave, pressing along the model normal); autonomous force-controlled scanning; and the
// safe state the watchdog asks for (zero master force, the slave holding or backing off along
// the contact normal). Behaviour changes ramp the master's gains and the slave's force; a new
// fixture under the tool moves the VF origin over a ramp whose length bounds the force rate.
// update() is real-time safe.

#include "vfreg/robot/control/fixture_spec.hpp"
#include "vfreg/robot/model/fixture_geometry.hpp"
#include "vfreg/robot/teleop/scan.hpp"

namespace vfreg::robot {

struct TeleOpOptions {
  double scale = 0.2;          // slave motion per master motion (dVRK's default)
  // Master–slave registration (the dVRK console's): the master base's axes in the slave's task
  // frame. Displacements, velocities and the rendered VF go through it.
  Mat3 R_task_master = Mat3::Identity();
  double force_N = 0.7;        // contact force along the model normal in VF teleoperation
  FixtureSpecOptions fixture;  // master VFs, gains in master units
  double switch_ramp_s = 0.05;          // gains ramp in over this after a behaviour change
  double force_rate_N_s = 10.0;         // the slave's force target changes at most this fast
  double swap_force_rate_N_s = 50.0;    // a fixture swap changes the VF force at most this fast
  double min_swap_ramp_s = 0.02;
  double backoff_m = 0.002;             // safe state: back off this far along the contact normal
  bool render_vf = true;                // false: VF teleoperation without the master's fixtures
};

struct TeleOpInput {
  double t = 0.0, dt = 0.002;
  MasterState master;
  SlaveState slave;
  const FixtureGeometry* fixture = nullptr;  // this cycle's snapshot (may be null)
  bool fault = false;
};

struct TeleOpOutput {
  MasterCommand master;
  SlaveCommand slave;
  Behavior behavior = Behavior::hold;
  int fixture_version = -1;
  bool contact_recorded = false;
  ContactSample contact;
};

class TeleOp {
 public:
  explicit TeleOp(const TeleOpOptions& options = {}) : o_(options) {}

  // The scan to run in Behavior::scan (configuration time: the controller owns its plan).
  void set_scan(ScanController* scan) { scan_ = scan; }
  // Asks for a behaviour; it takes effect at the next update (real-time safe).
  void request(Behavior b) { requested_ = b; }
  // Hold at a given point (task frame): the slave MLC drives there. Real-time safe.
  void hold_at(const Vec3& p) {
    requested_ = Behavior::hold;
    hold_target_ = p;
    hold_pending_ = true;
  }
  Behavior behavior() const { return behavior_; }
  TeleOpOutput update(const TeleOpInput& in);

  // Where the master and slave were tied together (task frame / master frame).
  const Vec3& master_anchor() const { return m0_; }
  const Vec3& slave_anchor() const { return s0_; }
  Vec3 to_master(const Vec3& p_task) const {
    return m0_ + o_.R_task_master.transpose() * (p_task - s0_) / o_.scale;
  }
  // The slave's target for a master position (and its velocity) while following.
  Vec3 to_task(const Vec3& p_master) const {
    return s0_ + o_.scale * (o_.R_task_master * (p_master - m0_));
  }
  const TeleOpOptions& options() const { return o_; }

 private:
  void enter(Behavior b, const TeleOpInput& in);
  ImpedanceSpec master_spec(const TeleOpInput& in, Vec3* normal);

  TeleOpOptions o_;
  ScanController* scan_ = nullptr;
  Behavior behavior_ = Behavior::hold, requested_ = Behavior::hold;
  bool first_ = true, clutched_ = false;  // clutched_: the clutch pressed or the operator away
  Vec3 m0_ = Vec3::Zero(), s0_ = Vec3::Zero(), hold_ = Vec3::Zero(), hold_target_ = Vec3::Zero();
  bool hold_pending_ = false;
  double switched_t_ = 0.0, force_cmd_ = 0.0;
  // Fixture swap ramp.
  int version_ = -1;
  Vec3 last_origin_ = Vec3::Zero(), swap_offset_ = Vec3::Zero();
  bool have_origin_ = false;
  double swap_t0_ = 0.0, swap_len_ = 0.0;
};

}  // namespace vfreg::robot
