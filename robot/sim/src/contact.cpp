#include "vfreg/robot/sim/contact.hpp"

#include <cmath>
#include <stdexcept>

namespace vfreg::robot {

PhantomContact::PhantomContact(geometry::TriangleMesh mesh_m, const ContactOptions& o)
    : surface_(std::move(mesh_m)), o_(o) {
  if (!(o.probe_radius_m > 0.0) || !(o.stiffness_N_m > 0.0) || o.damping_N_s_m < 0.0 ||
      o.friction < 0.0 || !(o.slip_speed_m_s > 0.0))
    throw std::invalid_argument(
        "PhantomContact: radius, stiffness and slip speed must be > 0, "
        "damping and friction >= 0");
}

geometry::TriangleMesh PhantomContact::deformed_mesh_m(const phantom::Phantom& ph) {
  geometry::TriangleMesh m = ph.deformed_mesh();
  m.vertices *= 1e-3;  // mm → m (the normals stay)
  return m;
}

ContactState PhantomContact::contact(const Vec3& center, const Vec3& velocity) const {
  ContactState s;
  if (!center.allFinite() || !velocity.allFinite()) return s;
  const geometry::MeshPoint c = surface_.closest(center);
  if (c.face < 0) return s;
  s.point = c.point;
  s.normal = c.normal;
  s.penetration_m = o_.probe_radius_m - c.distance;
  if (s.penetration_m <= 0.0) return s;
  const Vec3 n = c.normal;
  const double vn = n.dot(velocity);
  const double fn = std::max(0.0, o_.stiffness_N_m * s.penetration_m - o_.damping_N_s_m * vn);
  if (fn == 0.0) return s;
  s.touching = true;
  Vec3 f = fn * n;
  const Vec3 vt = velocity - vn * n;
  const double slide = vt.norm();
  if (o_.friction > 0.0 && slide > 0.0)
    f -= o_.friction * fn * std::tanh(slide / o_.slip_speed_m_s) * (vt / slide);
  s.wrench.force = f;
  return s;
}

}  // namespace vfreg::robot
