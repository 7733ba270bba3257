#pragma once
// What the phantom-family benchmarks (phantom_family, phantom_identifiability) share: the a-priori
// model they update and how they summarise a half of the family.

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "vfreg/fixture/model.hpp"
#include "vfreg/phantom/family.hpp"

namespace vfreg::perf {

// The section 4 model of a member: built from its mesh, laser scan and digitized curve, its points
// then replaced by the member's own sampling (stripped of normals where the member has none).
inline fixture::AprioriModel member_model(const phantom::Member& m) {
  fixture::AprioriModel model = fixture::build_model(m.model, m.curve_digitized, &m.laser_scan);
  model.points = m.model_points;
  return model;
}

// The mean of the two middle values for an even count (fixture::median takes the upper one); 0 for
// none.
inline double half_median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The family a benchmark's `family=NAME` names, spelt as phantom::to_string spells it; none for
// another name.
inline std::optional<phantom::FamilyKind> family_kind(const std::string& name) {
  for (const phantom::FamilyKind k : {phantom::FamilyKind::dome, phantom::FamilyKind::lobes})
    if (name == phantom::to_string(k)) return k;
  return std::nullopt;
}

}  // namespace vfreg::perf
