#pragma once
// Packed x y z rows between repeated wire fields and Eigen, checked (size, limit, finiteness).

#include <algorithm>
#include <cmath>
#include <string>

#include "vfreg/wire/geometry.hpp"

namespace vfreg::wire {

template <class Field>
geometry::Points rows_of(const Field& values, const std::string& field, const Limits& limits) {
  if (values.size() % 3 != 0)
    throw WireError(field + ": " + std::to_string(values.size()) +
                    " values, not a multiple of 3 (x y z per point)");
  const Eigen::Index n = values.size() / 3;
  if (n > limits.max_points)
    throw WireError(field + ": " + std::to_string(n) + " points, more than the limit of " +
                    std::to_string(limits.max_points));
  geometry::Points p(n, 3);
  for (Eigen::Index i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[static_cast<int>(i)]))
      throw WireError(field + ": point " + std::to_string(i / 3) + " is not finite");
    p.data()[i] = values[static_cast<int>(i)];
  }
  return p;
}

template <class Field>
void put_rows(const geometry::Points& p, Field* out) {
  out->Resize(static_cast<int>(p.size()), 0.0);
  std::copy(p.data(), p.data() + p.size(), out->mutable_data());
}

}  // namespace vfreg::wire
