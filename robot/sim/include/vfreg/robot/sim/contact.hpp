#pragma once
// The deformable phantom the probe touches: a surface mesh (metres, robot base frame) — read from
// a file or made by the phantom generator with its known deformation applied — and a probe sphere
// of radius r. Penetration δ = r − d (d the signed distance of the sphere's centre) gives a
// spring-damper normal force k·δ + b·δ̇ (never pulling), and Coulomb friction μ·|F_n| against the
// tangential sliding (μ = 0: lubricated, as with the glycerin of section 3.1). Real-time safe.

#include "vfreg/geometry/mesh_closest_point.hpp"
#include "vfreg/phantom/phantom.hpp"
#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot {

struct ContactOptions {
  double probe_radius_m = 0.003;
  double stiffness_N_m = 500.0;  // tissue-like silicone
  double damping_N_s_m = 2.0;
  double friction = 0.0;         // Coulomb μ
  double slip_speed_m_s = 1e-4;  // friction ramps in below this sliding speed (no chatter)
};

struct ContactState {
  bool touching = false;
  Wrench wrench;               // on the probe, base frame (force at the sphere's centre)
  Vec3 normal = Vec3::Zero();  // surface normal at the closest point
  Vec3 point = Vec3::Zero();   // closest surface point: the true contact location
  double penetration_m = 0.0;
};

class PhantomContact {
 public:
  // Throws std::invalid_argument for an invalid mesh or options (configuration time).
  PhantomContact(geometry::TriangleMesh mesh_m, const ContactOptions& options = {});
  // The phantom generator's deformed organ (its true deformation applied), in metres.
  static geometry::TriangleMesh deformed_mesh_m(const phantom::Phantom& phantom);

  // The force on a probe whose centre is at `center` moving at `velocity`. RT-safe.
  ContactState contact(const Vec3& center, const Vec3& velocity) const;
  const geometry::MeshClosestPoint& surface() const { return surface_; }
  const ContactOptions& options() const { return o_; }

 private:
  geometry::MeshClosestPoint surface_;
  ContactOptions o_;
};

}  // namespace vfreg::robot
