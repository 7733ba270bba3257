#include "vfreg/robot/planning/touch_gain.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace vfreg::robot {
namespace {

void require_options(const TouchGainOptions& o) {
  if (!(o.influence_radius_m > 0.0) || !std::isfinite(o.influence_radius_m))
    throw std::invalid_argument("TouchGainOptions: influence_radius_m must be finite and > 0");
  if (!(o.error_floor_m >= 0.0) || !std::isfinite(o.error_floor_m))
    throw std::invalid_argument("TouchGainOptions: error_floor_m must be finite and >= 0");
  if (!(o.pose_weight >= 0.0 && o.pose_weight <= 1.0))
    throw std::invalid_argument("TouchGainOptions: pose_weight must be in [0, 1]");
  if (!(o.pose_regularization > 0.0) || !std::isfinite(o.pose_regularization))
    throw std::invalid_argument("TouchGainOptions: pose_regularization must be finite and > 0");
}

}  // namespace

TouchGainModel::TouchGainModel(const geometry::Points& curve_m, const Eigen::VectorXd& error_m,
                               const geometry::PointSet& contacts, const TouchGainOptions& o)
    : curve_(curve_m), o_(o) {
  require_options(o);
  if (curve_m.rows() == 0) throw std::invalid_argument("next touch: the fixture has no curve");
  geometry::require_finite(curve_m, "next touch: curve");
  if (error_m.size() == 0)
    throw std::invalid_argument("next touch: the fixture's curve carries no confidence");
  geometry::require_errors(error_m, curve_m.rows(), "next touch: curve confidence");
  if (contacts.size() > 0 && !contacts.has_normals())
    throw std::invalid_argument("next touch: contacts without normals");
  geometry::require_valid(contacts, "next touch: contacts");
  const double floor2 = o.error_floor_m * o.error_floor_m;
  reducible_ = (error_m.array().square() - floor2).max(0.0).matrix();
  if (contacts.size() == 0) return;
  recorded_.add_all(contacts.points, contacts.normals);
  const geometry::PoseStability before(recorded_, o.pose_regularization);
  frame_ = before.frame();
  sensitivity2_.resize(curve_.rows());
  for (Eigen::Index i = 0; i < curve_.rows(); ++i)
    sensitivity2_[i] = std::pow(before.sensitivity(curve_.row(i).transpose()), 2);
}

TouchGain TouchGainModel::predict(const geometry::PointSet& added) const {
  TouchGain g;
  if (added.size() == 0) return g;
  const bool pose = sensitivity2_.size() > 0 && o_.pose_weight > 0.0;
  std::optional<geometry::PoseStability> after;
  if (pose) {
    geometry::PoseInformation with = recorded_;
    for (Eigen::Index k = 0; k < added.size(); ++k)
      with.add(added.points.row(k).transpose(), added.normals.row(k).transpose());
    after.emplace(with, frame_, o_.pose_regularization);  // before's frame and count
  }
  const double inv_2r2 = 1.0 / (2.0 * o_.influence_radius_m * o_.influence_radius_m);
  for (Eigen::Index i = 0; i < curve_.rows(); ++i) {
    const double e = reducible_[i];
    if (e <= 0.0) continue;
    const double d2 = (added.points.rowwise() - curve_.row(i)).rowwise().squaredNorm().minCoeff();
    const double w = std::exp(-d2 * inv_2r2);
    g.local_m2 += e * w;
    if (!pose) continue;
    const double s2 = std::pow(after->sensitivity(curve_.row(i).transpose()), 2);
    const double rho = std::max(0.0, 1.0 - s2 / sensitivity2_[i]);
    g.pose_m2 += e * (1.0 - w) * o_.pose_weight * rho;
  }
  return g;
}

}  // namespace vfreg::robot
