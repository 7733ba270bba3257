#pragma once
// What the phantom-family benchmarks (phantom_family, phantom_identifiability, global_start) share:
// the a-priori model they update, how they summarise a half of the family, and the members' inputs
// and truth written for an outside registration (perf/bcpd_baseline.py).

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "vfreg/fixture/model.hpp"
#include "vfreg/geometry/io/xyz.hpp"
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
  return v.empty()      ? 0.0
         : v.size() % 2 ? v[v.size() / 2]
                        : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

// The family a benchmark's `family=NAME` names, spelt as phantom::to_string spells it; none for
// another name.
inline std::optional<phantom::FamilyKind> family_kind(const std::string& name) {
  for (const phantom::FamilyKind k : {phantom::FamilyKind::dome, phantom::FamilyKind::lobes})
    if (name == phantom::to_string(k)) return k;
  return std::nullopt;
}

// A member's section 4 inputs and its truth under DIR/SEED/, as perf/bcpd_baseline.py reads them:
// model.xyz (the model's points, model frame), scan.xyz, curve.xyz (the model's curve C_a),
// truth.xyz (the deformed curve), model_truth.xyz (where the tissue took each model point),
// covered.txt (per model point, 1 over scanned tissue, else 0: the covered / explored RMS's set),
// member.txt (half, deformed, describe()).
inline void dump_member(const std::filesystem::path& dir, const phantom::Member& m,
                        const fixture::AprioriModel& model) {
  const std::filesystem::path d = dir / std::to_string(m.spec.seed);
  std::filesystem::create_directories(d);
  const geometry::Points& p = model.points.points;
  geometry::write_xyz(d / "model.xyz", {p, {}});
  geometry::write_xyz(d / "scan.xyz", {m.scan.points, {}});
  geometry::write_xyz(d / "curve.xyz", {model.curve, {}});
  geometry::write_xyz(d / "truth.xyz", {m.curve_truth, {}});
  geometry::write_xyz(d / "model_truth.xyz", {m.deform(p), {}});
  std::ofstream covered(d / "covered.txt");
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    covered << (m.explored(p(i, 0), p(i, 1)) ? 1 : 0) << '\n';
  std::ofstream(d / "member.txt") << (m.spec.held_out ? "held_out" : "tuning") << ' '
                                  << (m.spec.deformed() ? "deformed" : "undeformed") << ' '
                                  << m.spec.describe() << '\n';
}

}  // namespace vfreg::perf
