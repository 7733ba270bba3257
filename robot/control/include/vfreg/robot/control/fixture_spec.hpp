#pragma once
// The model-mediated fixture TeleOp renders on the master (section 2.3): the surface-following
// and curve-following VFs of Figs. 7-8 merged into the one compliance frame a servo_ci carries,
// for a ball probe: the closest surface point to the ball's centre is where it touches, so the
// frames sit one probe radius out along the normal. Where the fixture carries an estimated error
// per curve sample, the curve's gains soften as k / (1 + (e / e0)²). Real-time safe.

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/robot/control/vf_frames.hpp"

namespace vfreg::robot {

struct FixtureSpecOptions {
  SurfaceFollowingOptions surface;
  CurveFollowingOptions curve;
  double probe_radius_m = 0.003;
  double soften_error_m = 0.001;  // e0; ≤ 0: the estimate is ignored
  bool curve_enabled = true;      // false: the surface VF alone
};

struct FixtureSpec {
  ImpedanceSpec spec;          // task frame, m
  Vec3 normal = Vec3::Zero();  // model normal at the contact point (zero: no surface)
  Vec3 contact = Vec3::Zero(); // closest model surface point
  double curve_distance_m = -1.0;  // from the contact point to the curve; < 0: not active
  double curve_gain = 0.0;         // the softening factor applied (1: none)
};

// p: the probe ball's centre (task frame). curve_error_m: empty, or one per curve row.
FixtureSpec fixture_spec(const geometry::MeshClosestPoint& surface, const geometry::Points& curve,
                         const Eigen::VectorXd& curve_error_m, const Vec3& p,
                         const FixtureSpecOptions& options = {});

}  // namespace vfreg::robot
