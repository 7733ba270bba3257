#include "vfreg/robot/control/fixture_spec.hpp"

#include "vfreg/geometry/polyline.hpp"

namespace vfreg::robot {

FixtureSpec fixture_spec(const geometry::MeshClosestPoint& surface, const geometry::Points& curve,
                         const Eigen::VectorXd& curve_error_m, const Vec3& p,
                         const FixtureSpecOptions& o) {
  FixtureSpec out;
  if (surface.mesh().face_count() == 0 || !p.allFinite()) return out;
  const geometry::MeshPoint c = surface.closest(p);
  if (c.face < 0 || c.normal.squaredNorm() < 0.5) return out;
  out.normal = c.normal;
  out.contact = c.point;
  ImpedanceSpec& s = out.spec;
  s.enabled = true;
  // Fig. 7: a wall at the probe-centre offset of the surface, free above it.
  s.p_c = c.point + c.normal * o.probe_radius_m;
  s.R_c = frame_from(c.normal, Vec3::UnitX());
  s.k_neg.z() = -o.surface.stiffness_N_m;
  s.b_neg.z() = -o.surface.damping_N_s_m;
  s.a_neg.z() = o.surface.bias_N;
  if (!o.curve_enabled || curve.rows() < 2) return out;
  const geometry::PolylinePoint k = geometry::closest_point_on_polyline(curve, c.point);
  if (k.segment < 0 || k.distance > o.curve.activation_distance_m) return out;
  // Fig. 8 in the same frame: X along the tangent (made normal to the surface's Z), Y across.
  double gain = 1.0;
  if (o.soften_error_m > 0.0 && curve_error_m.size() == curve.rows()) {
    const Eigen::Index a = k.segment, b = std::min<Eigen::Index>(k.segment + 1, curve.rows() - 1);
    const double e = ((1.0 - k.t) * curve_error_m[a] + k.t * curve_error_m[b]) / o.soften_error_m;
    gain = 1.0 / (1.0 + e * e);
  }
  out.curve_distance_m = k.distance;
  out.curve_gain = gain;
  s.R_c = frame_from(c.normal, k.tangent);
  // The origin on the curve (lifted by the probe radius) but at the wall's height along Z.
  const Vec3 on_curve = k.point + c.normal * o.probe_radius_m;
  s.p_c = on_curve + c.normal * c.normal.dot(s.p_c - on_curve);
  s.k_pos.y() = s.k_neg.y() = -o.curve.stiffness_N_m * gain;
  s.b_pos.y() = s.b_neg.y() = -o.curve.damping_N_s_m * gain;
  return out;
}

}  // namespace vfreg::robot
