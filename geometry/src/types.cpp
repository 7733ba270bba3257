#include "vfreg/geometry/types.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace vfreg::geometry {

void require_finite(const Points& points, std::string_view what) {
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    if (!points.row(i).allFinite()) {
      throw std::invalid_argument(std::string(what) + ": row " + std::to_string(i) +
                                  " has a NaN or infinite coordinate");
    }
  }
}

void require_errors(const Eigen::Ref<const Eigen::VectorXd>& errors, Eigen::Index count,
                    std::string_view what) {
  if (errors.size() == 0) return;
  if (errors.size() != count) {
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(errors.size()) +
                                " values for " + std::to_string(count) + " elements");
  }
  for (Eigen::Index i = 0; i < errors.size(); ++i) {
    if (!std::isfinite(errors[i]) || errors[i] < 0.0) {
      throw std::invalid_argument(std::string(what) + ": value " + std::to_string(i) +
                                  " is not a finite error >= 0");
    }
  }
}

void require_valid(const PointSet& set, std::string_view what) {
  require_finite(set.points, what);
  if (set.has_normals()) {
    if (set.normals.rows() != set.points.rows()) {
      throw std::invalid_argument(std::string(what) + ": " + std::to_string(set.normals.rows()) +
                                  " normals for " + std::to_string(set.points.rows()) + " points");
    }
    require_finite(set.normals, std::string(what) + " normals");
  }
}

}  // namespace vfreg::geometry
