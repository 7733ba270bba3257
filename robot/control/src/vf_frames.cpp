#include "vfreg/robot/control/vf_frames.hpp"

#include "vfreg/geometry/polyline.hpp"

namespace vfreg::robot {

Mat3 frame_from(const Vec3& z, const Vec3& x_hint) {
  Vec3 x = x_hint - x_hint.dot(z) * z;
  if (x.squaredNorm() < 1e-12) x = z.unitOrthogonal();
  x.normalize();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

ImpedanceSpec surface_following(const geometry::MeshClosestPoint& surface, const Vec3& p,
                                const SurfaceFollowingOptions& o) {
  ImpedanceSpec s;
  if (surface.mesh().face_count() == 0 || !p.allFinite()) return s;
  const geometry::MeshPoint c = surface.closest(p);
  if (c.face < 0 || c.normal.squaredNorm() < 0.5) return s;
  s.enabled = true;
  s.p_c = c.point;
  s.R_c = frame_from(c.normal, Vec3::UnitX());
  // Signed gains: k⁺ = 0 (free above the surface), a large negative k⁻ below it, so that
  // g_z = k⁻·e_z > 0 pushes back out; b⁻ < 0 damps the motion into the surface.
  s.k_neg.z() = -o.stiffness_N_m;
  s.b_neg.z() = -o.damping_N_s_m;
  s.a_neg.z() = o.bias_N;
  return s;
}

ImpedanceSpec curve_following(const geometry::MeshClosestPoint& surface,
                              const geometry::Points& curve, const Vec3& p,
                              const CurveFollowingOptions& o) {
  ImpedanceSpec s;
  if (curve.rows() < 2 || surface.mesh().face_count() == 0 || !p.allFinite()) return s;
  const geometry::PolylinePoint c = geometry::closest_point_on_polyline(curve, p);
  if (c.segment < 0 || c.distance > o.activation_distance_m) return s;
  const geometry::MeshPoint on_surface = surface.closest(c.point);
  const Vec3 z = on_surface.normal.squaredNorm() > 0.5 ? on_surface.normal : Vec3::UnitZ();
  s.enabled = true;
  s.p_c = c.point;
  s.R_c = frame_from(z, c.tangent);              // X along the tangent (free), Y = Z × X
  s.k_pos.y() = s.k_neg.y() = -o.stiffness_N_m;  // restoring on both sides of the curve
  s.b_pos.y() = s.b_neg.y() = -o.damping_N_s_m;
  return s;
}

}  // namespace vfreg::robot
