#include "vfreg/geometry/types.hpp"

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
