#include "vfreg/wire/convert.hpp"

#include <cmath>

#include "rows.hpp"

namespace vfreg::wire {
namespace {

using geometry::Points;

template <class Field>
geometry::Vec3 vec3(const Field& f, const std::string& field) {
  if (f.size() != 3) throw WireError(field + ": needs 3 values, has " + std::to_string(f.size()));
  geometry::Vec3 v(f[0], f[1], f[2]);
  if (!v.allFinite()) throw WireError(field + ": not finite");
  return v;
}

template <class Field>
geometry::Mat3 mat3(const Field& f, const std::string& field) {
  if (f.size() != 9) throw WireError(field + ": needs 9 values, has " + std::to_string(f.size()));
  geometry::Mat3 m;
  for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = f[i];
  if (!m.allFinite()) throw WireError(field + ": not finite");
  return m;
}

template <class Field>
void put_mat3(const geometry::Mat3& m, Field* out) {
  for (int i = 0; i < 9; ++i) out->Add(m(i / 3, i % 3));
}

template <class Field>
void put_vec3(const geometry::Vec3& v, Field* out) {
  for (int i = 0; i < 3; ++i) out->Add(v[i]);
}

}  // namespace

registration::Transform from_proto(const v1::Transform& m, const std::string& field) {
  registration::Transform t;
  for (int i = 0; i < m.stages_size(); ++i) {
    const std::string f = field + ".stages[" + std::to_string(i) + "]";
    const auto& s = m.stages(i);
    switch (s.stage_case()) {
      case v1::Transform::Stage::kRigid: {
        registration::RigidStage r;
        r.similarity.R = mat3(s.rigid().rotation(), f + ".rotation");
        r.similarity.t = vec3(s.rigid().translation(), f + ".translation");
        r.similarity.s = s.rigid().scale();
        if (!(r.similarity.s > 0.0) || !std::isfinite(r.similarity.s))
          throw WireError(f + ".scale: must be positive");
        t.append(r);
        break;
      }
      case v1::Transform::Stage::kAffine: {
        registration::AffineStage a;
        a.B = mat3(s.affine().matrix(), f + ".matrix");
        a.t = vec3(s.affine().translation(), f + ".translation");
        t.append(a);
        break;
      }
      case v1::Transform::Stage::kNonrigid: {
        const auto& n = s.nonrigid();
        registration::NonrigidStage r;
        r.normalization.center = vec3(n.normalization_center(), f + ".normalization_center");
        r.normalization.scale = n.normalization_scale();
        if (!(r.normalization.scale > 0.0) || !std::isfinite(r.normalization.scale))
          throw WireError(f + ".normalization_scale: must be positive");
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
          throw WireError(f + ".kernel_width: must be positive");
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

void to_proto(const registration::IterationInfo& i, v1::Progress* m) {
  m->set_iteration(i.iteration);
  m->set_sigma2(i.sigma2);
  m->set_objective(i.objective);
  m->set_change(i.change);
}

registration::IterationInfo from_proto(const v1::Progress& m) {
  return {m.iteration(), m.sigma2(), m.objective(), m.change()};
}

void to_proto(const registration::RegistrationStats& s, v1::RegistrationStats* m) {
  m->set_iterations(s.iterations);
  m->set_truncated_iterations(s.truncated_iterations);
  m->set_sigma2(s.sigma2);
  m->set_objective(s.objective);
  m->set_seconds_setup(s.seconds_setup);
  m->set_seconds_estep(s.seconds_estep);
  m->set_seconds_mstep(s.seconds_mstep);
  m->set_seconds_total(s.seconds_total);
  m->set_pairs(s.pairs);
  m->set_solver(s.solver);
  m->set_rank(s.rank);
  m->set_termination(registration::to_string(s.termination));
}

registration::RegistrationStats from_proto(const v1::RegistrationStats& m) {
  registration::RegistrationStats s;
  s.iterations = m.iterations();
  s.truncated_iterations = m.truncated_iterations();
  s.sigma2 = m.sigma2();
  s.objective = m.objective();
  s.seconds_setup = m.seconds_setup();
  s.seconds_estep = m.seconds_estep();
  s.seconds_mstep = m.seconds_mstep();
  s.seconds_total = m.seconds_total();
  s.pairs = m.pairs();
  s.solver = m.solver();
  s.rank = m.rank();
  s.termination = m.termination() == "converged"   ? registration::Termination::converged
                  : m.termination() == "cancelled" ? registration::Termination::cancelled
                                                   : registration::Termination::max_iterations;
  return s;
}

void to_proto(const registration::Correspondences& c, v1::Correspondences* m) {
  m->mutable_index()->Add(c.index.data(), c.index.data() + c.index.size());
  m->mutable_posterior()->Add(c.posterior.data(), c.posterior.data() + c.posterior.size());
  m->mutable_reverse()->Add(c.reverse.data(), c.reverse.data() + c.reverse.size());
}

registration::Correspondences from_proto(const v1::Correspondences& m, const std::string& field) {
  if (m.posterior_size() != m.index_size())
    throw WireError(field + ".posterior: " + std::to_string(m.posterior_size()) + " values for " +
                    std::to_string(m.index_size()) + " indices");
  registration::Correspondences c;
  c.index = Eigen::Map<const Eigen::VectorXi>(m.index().data(), m.index_size());
  c.posterior = Eigen::Map<const Eigen::VectorXd>(m.posterior().data(), m.posterior_size());
  c.reverse = Eigen::Map<const Eigen::VectorXi>(m.reverse().data(), m.reverse_size());
  return c;
}

void to_proto(const fixture::ModelInfo& i, v1::ModelInfo* m) {
  m->set_name(i.name);
  m->set_versions(i.versions);
  m->set_points(i.points);
  m->set_curve_points(i.curve_points);
  m->set_curve_fit_rms_mm(i.curve_fit_rms);
}

fixture::ModelInfo from_proto(const v1::ModelInfo& m) {
  return {m.name(), m.versions(), static_cast<std::size_t>(m.points()),
          static_cast<std::size_t>(m.curve_points()), m.curve_fit_rms_mm()};
}

void to_proto(const std::string& name, const fixture::FixtureVersion& v, v1::FixtureVersion* m) {
  m->set_name(name);
  m->set_version(v.version);
  to_proto(v.curve, m->mutable_curve());
  to_proto(v.mesh, m->mutable_mesh());
  to_proto(v.points, m->mutable_points());
  to_proto(v.correspondences, m->mutable_correspondences());
  to_proto(v.stats, m->mutable_stats());
  m->mutable_curve_confidence_mm()->Add(v.curve_confidence_mm.data(),
                                        v.curve_confidence_mm.data() + v.curve_confidence_mm.size());
  m->mutable_vertex_confidence_mm()->Add(
      v.vertex_confidence_mm.data(), v.vertex_confidence_mm.data() + v.vertex_confidence_mm.size());
}

fixture::FixtureVersion from_proto(const v1::FixtureVersion& m, const std::string& field,
                                   const Limits& limits) {
  fixture::FixtureVersion v;
  v.version = m.version();
  v.curve = from_proto(m.curve(), field + ".curve", limits);
  v.mesh = from_proto(m.mesh(), field + ".mesh", limits);
  v.points = from_proto(m.points(), field + ".points", limits);
  v.correspondences = from_proto(m.correspondences(), field + ".correspondences");
  v.stats = from_proto(m.stats());
  v.curve_confidence_mm =
      errors_from_proto(m.curve_confidence_mm(), v.curve.rows(), field + ".curve_confidence_mm");
  v.vertex_confidence_mm = errors_from_proto(m.vertex_confidence_mm(), v.mesh.vertex_count(),
                                             field + ".vertex_confidence_mm");
  return v;
}

}  // namespace vfreg::wire
