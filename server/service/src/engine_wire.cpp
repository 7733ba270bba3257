#include "vfreg/service/engine_wire.hpp"

#include <cmath>

#include "vfreg/wire/convert.hpp"
#include "vfreg/wire/rows.hpp"

namespace vfreg::wire {

using geometry::Points;

registration::Transform from_proto(const v1::Transform& m, const std::string& field) {
  registration::Transform t;
  for (int i = 0; i < m.stages_size(); ++i) {
    const std::string f = field + ".stages[" + std::to_string(i) + "]";
    const auto& s = m.stages(i);
    switch (s.stage_case()) {
      case v1::Transform::Stage::kRigid: {
        registration::RigidStage r;
        r.similarity.R = mat3_of(s.rigid().rotation(), f + ".rotation");
        r.similarity.t = vec3_of(s.rigid().translation(), f + ".translation");
        r.similarity.s = s.rigid().scale();
        if (!(r.similarity.s > 0.0) || !std::isfinite(r.similarity.s))
          throw WireError(f + ".scale: must be finite and > 0");
        t.append(r);
        break;
      }
      case v1::Transform::Stage::kAffine: {
        registration::AffineStage a;
        a.B = mat3_of(s.affine().matrix(), f + ".matrix");
        a.t = vec3_of(s.affine().translation(), f + ".translation");
        t.append(a);
        break;
      }
      case v1::Transform::Stage::kNonrigid: {
        const auto& n = s.nonrigid();
        registration::NonrigidStage r;
        r.normalization.center = vec3_of(n.normalization_center(), f + ".normalization_center");
        r.normalization.scale = n.normalization_scale();
        if (!(r.normalization.scale > 0.0) || !std::isfinite(r.normalization.scale))
          throw WireError(f + ".normalization_scale: must be finite and > 0");
        r.centers = from_proto(n.centers(), f + ".centers").points;
        const Points c = rows_of(n.coefficients(), f + ".coefficients", Limits{});
        if (c.rows() != r.centers.rows())
          throw WireError(f + ".coefficients: " + std::to_string(c.rows()) + " rows for " +
                          std::to_string(r.centers.rows()) + " centres");
        r.coefficients = c;
        r.kernel.kind = n.kernel() == v1::NonrigidStage::WENDLAND
                            ? registration::KernelKind::wendland
                            : registration::KernelKind::gaussian;
        r.kernel.width = n.kernel_width();
        if (!(r.kernel.width > 0.0) || !std::isfinite(r.kernel.width))
          throw WireError(f + ".kernel_width: must be finite and > 0");
        t.append(std::move(r));
        break;
      }
      default:
        throw WireError(f + ": empty stage");
    }
  }
  return t;
}

void to_proto(const registration::Transform& t, v1::Transform* m) {
  for (const auto& stage : t.stages()) {
    auto* s = m->add_stages();
    if (const auto* r = std::get_if<registration::RigidStage>(&stage)) {
      put_mat3(r->similarity.R, s->mutable_rigid()->mutable_rotation());
      put_vec3(r->similarity.t, s->mutable_rigid()->mutable_translation());
      s->mutable_rigid()->set_scale(r->similarity.s);
    } else if (const auto* a = std::get_if<registration::AffineStage>(&stage)) {
      put_mat3(a->B, s->mutable_affine()->mutable_matrix());
      put_vec3(a->t, s->mutable_affine()->mutable_translation());
    } else {
      const auto& n = std::get<registration::NonrigidStage>(stage);
      auto* o = s->mutable_nonrigid();
      put_vec3(n.normalization.center, o->mutable_normalization_center());
      o->set_normalization_scale(n.normalization.scale);
      to_proto(n.centers, o->mutable_centers());
      const Points c = n.coefficients;  // row-major copy
      put_rows(c, o->mutable_coefficients());
      o->set_kernel(n.kernel.kind == registration::KernelKind::wendland
                        ? v1::NonrigidStage::WENDLAND
                        : v1::NonrigidStage::GAUSSIAN);
      o->set_kernel_width(n.kernel.width);
    }
  }
}

void to_proto(const std::string& name, const fixture::FixtureVersion& v, v1::FixtureVersion* m) {
  m->set_name(name);
  m->set_version(v.version);
  to_proto(v.curve, m->mutable_curve());
  to_proto(v.mesh, m->mutable_mesh());
  to_proto(v.points, m->mutable_points());
  to_proto(v.correspondences, m->mutable_correspondences());
  to_proto(v.stats, m->mutable_stats());
  to_proto(v.fit_check, m->mutable_fit_check());
  m->set_provisional(v.provisional);
  m->mutable_curve_confidence_mm()->Add(
      v.curve_confidence_mm.data(), v.curve_confidence_mm.data() + v.curve_confidence_mm.size());
  m->mutable_vertex_confidence_mm()->Add(
      v.vertex_confidence_mm.data(), v.vertex_confidence_mm.data() + v.vertex_confidence_mm.size());
}

}  // namespace vfreg::wire
