#include "vfreg/registration/transform.hpp"

namespace vfreg::registration {
namespace {

struct Apply {
  const Points& z;
  Points operator()(const RigidStage& s) const { return s.similarity.apply(z); }
  Points operator()(const AffineStage& s) const {
    Points out = z * s.B.transpose();
    out.rowwise() += s.t.transpose();
    return out;
  }
  Points operator()(const NonrigidStage& s) const {
    const Points zn = s.normalization.apply(z);
    return s.normalization.undo(Points(zn + kernel_apply(zn, s.centers, s.coefficients, s.kernel)));
  }
};

}  // namespace

Points Transform::apply(const Points& z) const {
  Points out = z;
  for (const Stage& stage : stages_) out = std::visit(Apply{out}, stage);
  return out;
}

Vec3 Transform::apply(const Vec3& z) const {
  Points p(1, 3);
  p.row(0) = z.transpose();
  return apply(p).row(0).transpose();
}

std::string Transform::kind() const {
  if (stages_.empty()) return "identity";
  std::string out;
  for (const Stage& stage : stages_) {
    if (!out.empty()) out += "+";
    out += std::holds_alternative<RigidStage>(stage)    ? "rigid"
           : std::holds_alternative<AffineStage>(stage) ? "affine"
                                                        : "nonrigid";
  }
  return out;
}

}  // namespace vfreg::registration
