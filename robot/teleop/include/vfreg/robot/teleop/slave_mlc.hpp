#pragma once
// The slave's MLC loop step at 500 Hz for each kind of slave, from TeleOp's task-frame command to
// the arm's own servo commands: the PSM's admittance MLC (Fig. 4) with resolved rates and the
// wrist optimizer of eq. 2 (servo_jp), or the Cartesian stage's hybrid MLC (Fig. 5; servo_cv +
// servo_cf). Both also turn the arm's measurements into the task frame. Real-time safe after
// construction.

#include "vfreg/robot/control/cartesian_mlc.hpp"
#include "vfreg/robot/control/psm_mlc.hpp"
#include "vfreg/robot/hw/slave_arm.hpp"
#include "vfreg/robot/planning/wrist_optimizer.hpp"
#include "vfreg/robot/teleop/signals.hpp"

namespace vfreg::robot {

class SlaveMlc {
 public:
  explicit SlaveMlc(const Pose& T_base_task) : T_base_task_(T_base_task) {}
  virtual ~SlaveMlc() = default;
  // One MLC cycle: the arm's servo_* for the command; what the arm answered (the worst of its
  // answers: invalid, a non-finite value the law produced, is the supervisor's fault). RT-safe.
  virtual Status update(const SlaveCommand& command, const SlaveState& state, double dt) = 0;
  // Forgets what earlier cycles left (goals, integrals): the next update starts from the arm's
  // measured state. RT-safe.
  virtual void reset() = 0;
  // The probe centre and its velocity in the task frame, from the arm's measurements. RT-safe.
  void measure(const SlaveArm& arm, Vec3* p, Vec3* v) const;
  Vec3 to_task_vector(const Vec3& v_base) const { return T_base_task_.linear().transpose() * v_base; }
  const Pose& T_base_task() const { return T_base_task_; }

 protected:
  Pose T_base_task_;
};

struct PsmSlaveOptions {
  PsmMlcOptions mlc;
  WristOptimizerOptions wrist{20, 0.5, 1.0, 1e-3};  // a few warm-started steps per cycle
  bool optimize_wrist = true;                        // eq. 2 while in contact and moving
};

class PsmSlaveMlc final : public SlaveMlc {
 public:
  PsmSlaveMlc(SlaveArm& arm, const PsmKinematics& kinematics, const Pose& T_base_task,
              const PsmSlaveOptions& options = {});
  Status update(const SlaveCommand& command, const SlaveState& state, double dt) override;
  void reset() override;

 private:
  SlaveArm& arm_;
  PsmKinematics k_;
  PsmSlaveOptions o_;
  PsmMlc mlc_;
  Mat3 R_des_;
};

class StageSlaveMlc final : public SlaveMlc {
 public:
  StageSlaveMlc(SlaveArm& arm, const CartesianMlcOptions& options = {});
  Status update(const SlaveCommand& command, const SlaveState& state, double dt) override;
  void reset() override { mlc_.reset(); }

 private:
  SlaveArm& arm_;
  CartesianMlc mlc_;
};

}  // namespace vfreg::robot
