// vfreg phantom: writes the synthetic organ phantom, its scans and its ground truth; with --family,
// one member of a phantom family (geometry/phantom/family.hpp) under the same file names.

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "vfreg/geometry/io/io.hpp"
#include "vfreg/geometry/io/markups.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/family.hpp"
#include "vfreg/phantom/phantom.hpp"

namespace vfreg::cli {
namespace {

struct PhantomArgs {
  std::string out_dir;
  phantom::PhantomOptions options;
  double model_spacing = 1.5;  // mm between the a-priori model's sample points (P_a)
  double curve_spacing = 0.5;  // mm between the planned curve's samples
  std::string family;          // dome | lobes: a family member instead of the single phantom
  std::uint64_t member_seed = 0;
  std::uint64_t family_first = 0;  // the family's first seed; 0: the member seed's hundred's
};

// The directory, made; and a writer that records each file's path under its key.
class OutDir {
 public:
  explicit OutDir(const std::string& dir) : dir_(dir) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) throw Failure{kBadInput, dir + ": " + ec.message()};
  }
  std::filesystem::path put(const char* key, const std::string& name) {
    files_[key] = (dir_ / name).string();
    return dir_ / name;
  }
  const std::filesystem::path& dir() const { return dir_; }
  const nlohmann::json& files() const { return files_; }

 private:
  std::filesystem::path dir_;
  nlohmann::json files_ = nlohmann::json::object();
};

int run_single(const PhantomArgs& a, const GlobalOptions& g) {
  phantom::Phantom ph;
  try {
    ph = phantom::make_phantom(a.options);
  } catch (const std::invalid_argument& e) {
    throw Failure{kUsage, e.what()};
  }
  OutDir out(a.out_dir);
  const geometry::PointSet Pa =
      geometry::sample_surface(ph.model, {.spacing = a.model_spacing, .seed = a.options.seed + 7});
  try {
    geometry::write_mesh(out.put("model_mesh", "model.stl"), ph.model);
    geometry::write_point_set(out.put("model_points", "model_points.ply"), Pa);
    geometry::write_curve(out.put("curve_model", "curve_model.csv"),
                          geometry::resample_polyline(ph.curve_model, a.curve_spacing));
    geometry::write_point_set(out.put("laser_scan", "laser_scan.ply"), ph.laser_scan);
    geometry::write_markups(out.put("curve_digitized", "curve_digitized.mrk.json"),
                            {ph.curve_digitized, geometry::CoordinateSystem::LPS, "Curve", "VF"});
    geometry::write_point_set(out.put("exploration", "exploration.ply"), ph.exploration);
    geometry::write_curve(out.put("curve_truth", "curve_truth.csv"), ph.curve_deformed);
    geometry::write_curve(out.put("curve_truth_digitized", "curve_truth_digitized.csv"),
                          ph.curve_truth_digitized);
    // The moved tissue itself (what a robot simulator touches) and a dense laser scan of it, the
    // baseline of the paper's Table 1 (CSV: plain columns a plotting script reads as they are).
    geometry::write_mesh(out.put("tissue_mesh", "tissue.stl"), ph.deformed_mesh());
    geometry::write_point_set(
        out.put("laser_scan_deformed", "laser_scan_deformed.csv"),
        phantom::deformed_laser_scan(ph, a.options.laser_points, a.options.laser_noise_mm,
                                     a.options.seed + 100));
    geometry::write_point_set(out.put("model_points_truth", "model_points_truth.ply"),
                              {ph.deform(Pa.points), {}});
  } catch (const std::exception& e) {
    throw Failure{kBadInput, e.what()};
  }
  const auto& o = a.options;
  nlohmann::json report = {{"command", "phantom"},
                           {"out_dir", a.out_dir},
                           {"seed", o.seed},
                           {"files", out.files()},
                           {"model_points", Pa.size()},
                           {"exploration_points", ph.exploration.size()},
                           {"exploration_outliers", ph.exploration.size() - ph.exploration_inliers},
                           {"options",
                            {{"bend_mm", o.bend_mm},
                             {"rotation_deg", o.rotation_deg},
                             {"translation_mm", o.translation_mm},
                             {"exploration_noise_mm", o.exploration_noise_mm},
                             {"outlier_fraction", o.outlier_fraction},
                             {"cell_mm", o.cell_mm},
                             {"laser_points", o.laser_points},
                             {"digitizer_noise_mm", o.digitizer_noise_mm},
                             {"explore_x_mm", o.explore_x_mm},
                             {"explore_y_mm", o.explore_y_mm},
                             {"line_spacing_mm", o.line_spacing_mm},
                             {"skipped_lines", o.skipped_lines}}}};
  write_report((out.dir() / "phantom.json").string(), report);
  std::ostringstream summary;
  summary << "phantom (seed " << o.seed << ") written to " << a.out_dir << ": model " << Pa.size()
          << " points, exploration " << ph.exploration.size() << " points ("
          << report["exploration_outliers"] << " outliers), moved " << o.rotation_deg << " deg / "
          << o.translation_mm << " mm and bent " << o.bend_mm << " mm\n";
  emit(g, report, summary.str());
  return kOk;
}

// A member's spec depends on its place in the family (its categories cycle over the index), not
// on its seed alone: the member of seed N is the (N − first)-th of the family from `first`. The
// default first seed is the hundred's (1, 101, …, 1001, …), as the benchmarks number their slices.
phantom::MemberSpec member_spec(phantom::FamilyKind kind, std::uint64_t seed, std::uint64_t first) {
  if (first == 0) first = (seed - 1) / 100 * 100 + 1;
  if (first > seed)
    throw Failure{kUsage, "--family-first " + std::to_string(first) + " is after --member-seed " +
                              std::to_string(seed)};
  const std::uint64_t index = seed - first;
  if (index > 10000) throw Failure{kUsage, "--member-seed: more than 10000 after --family-first"};
  const int count = static_cast<int>(std::max<std::uint64_t>(index + 1, 2));  // family_specs: ≥ 2
  return phantom::family_specs(count, first, kind)[index];
}

// The member's true deformation applied to a dense laser scan of its model: Table 1's laser
// baseline, drawn as phantom::deformed_laser_scan draws the single phantom's (20000 points,
// 0.1 mm noise a coordinate).
geometry::PointSet member_deformed_laser_scan(const phantom::Member& m) {
  const geometry::PointSet undeformed = geometry::sample_surface(
      m.model,
      {.count = 20000, .seed = m.spec.seed + 100, .method = geometry::SamplingMethod::random});
  geometry::Points p = m.deform(undeformed.points);
  std::mt19937_64 rng(m.spec.seed + 101);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (Eigen::Index i = 0; i < p.size(); ++i) p.data()[i] += noise(rng);
  return {p, {}};
}

int run_member(const PhantomArgs& a, const GlobalOptions& g) {
  const phantom::FamilyKind kind =
      a.family == "dome" ? phantom::FamilyKind::dome : phantom::FamilyKind::lobes;
  const phantom::MemberSpec spec = member_spec(kind, a.member_seed, a.family_first);
  phantom::Member m;
  try {
    m = phantom::make_member(spec);
  } catch (const std::invalid_argument& e) {
    throw Failure{kUsage, e.what()};
  }
  OutDir out(a.out_dir);
  try {
    geometry::write_mesh(out.put("model_mesh", "model.stl"), m.model);
    // The member's own sampling of its model (even, random or the mesh's vertices; normals or
    // none), as the family's benchmarks register it.
    geometry::write_point_set(out.put("model_points", "model_points.ply"), m.model_points);
    geometry::write_curve(out.put("curve_model", "curve_model.csv"),
                          geometry::resample_polyline(m.curve_model, a.curve_spacing));
    geometry::write_point_set(out.put("laser_scan", "laser_scan.ply"), m.laser_scan);
    geometry::write_markups(out.put("curve_digitized", "curve_digitized.mrk.json"),
                            {m.curve_digitized, geometry::CoordinateSystem::LPS, "Curve", "VF"});
    geometry::write_point_set(out.put("exploration", "exploration.ply"), m.scan);
    geometry::write_curve(out.put("curve_truth", "curve_truth.csv"), m.curve_truth);
    geometry::write_mesh(out.put("tissue_mesh", "tissue.stl"), m.deformed_mesh());
    geometry::write_point_set(out.put("laser_scan_deformed", "laser_scan_deformed.csv"),
                              member_deformed_laser_scan(m));
    geometry::write_point_set(out.put("model_points_truth", "model_points_truth.ply"),
                              {m.deform(m.model_points.points), {}});
    // No curve_truth_digitized.csv: a member has no digitized ground truth.
  } catch (const std::exception& e) {
    throw Failure{kBadInput, e.what()};
  }
  const phantom::MemberSpec& s = m.spec;
  nlohmann::json report = {{"command", "phantom"},
                           {"out_dir", a.out_dir},
                           {"seed", s.seed},
                           {"files", out.files()},
                           {"model_points", m.model_points.size()},
                           {"exploration_points", m.scan.size()},
                           {"exploration_outliers", m.scan.size() - m.scan_inliers},
                           {"member",
                            {{"family", phantom::to_string(s.kind)},
                             {"seed", s.seed},
                             {"first_seed", s.seed - static_cast<std::uint64_t>(s.index)},
                             {"index", s.index},
                             {"half", s.held_out ? "held_out" : "tuning"},
                             {"deformed", s.deformed()},
                             {"describe", s.describe()},
                             {"rotation_deg", s.rotation_deg},
                             {"translation_mm", s.translation_mm},
                             {"coverage", m.coverage},
                             {"curve_explored_share", m.curve_explored_share}}}};
  write_report((out.dir() / "phantom.json").string(), report);
  std::ostringstream summary;
  summary << phantom::to_string(s.kind) << " member (seed " << s.seed << ", "
          << (s.held_out ? "held out" : "tuning") << " half) written to " << a.out_dir << ": "
          << s.describe() << "\n";
  emit(g, report, summary.str());
  return kOk;
}

}  // namespace

Run add_phantom(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<PhantomArgs>();
  auto& o = args->options;
  CLI::App* cmd = app.add_subcommand(
      "phantom", "Write the synthetic organ phantom, its simulated scans and ground truth");
  cmd->add_option("--out-dir", args->out_dir, "Directory for the files")->required();
  // The single phantom's shape: none of these go with --family.
  std::vector<CLI::Option*> single = {
      cmd->add_option("--seed", o.seed, "Random seed: the same seed gives the same phantom"),
      cmd->add_option("--bend", o.bend_mm, "Bending of the tissue, mm")
          ->check(CLI::NonNegativeNumber),
      cmd->add_option("--rotation", o.rotation_deg, "Rigid rotation of the tissue, degrees"),
      cmd->add_option("--translation", o.translation_mm, "Rigid shift of the tissue, mm"),
      cmd->add_option("--noise", o.exploration_noise_mm, "Exploration noise, mm")
          ->check(CLI::NonNegativeNumber),
      cmd->add_option("--outliers", o.outlier_fraction, "Share of outliers in the exploration")
          ->check(CLI::Range(0.0, 1.0)),
      cmd->add_option("--explore-x", o.explore_x_mm, "Explored extent along x, mm")
          ->check(CLI::PositiveNumber),
      cmd->add_option("--explore-y", o.explore_y_mm, "Explored extent along y, mm")
          ->check(CLI::PositiveNumber),
      cmd->add_option("--line-spacing", o.line_spacing_mm, "Raster line spacing, mm")
          ->check(CLI::PositiveNumber),
      cmd->add_option("--cell", o.cell_mm, "Resolution of the a-priori mesh, mm")
          ->check(CLI::PositiveNumber),
      cmd->add_option("--laser-points", o.laser_points, "Points of each laser scan")
          ->check(CLI::PositiveNumber),
      cmd->add_option("--model-spacing", args->model_spacing,
                      "Spacing of the model's sample points, mm")
          ->check(CLI::PositiveNumber)};
  CLI::Option* family =
      cmd->add_option(
             "--family", args->family,
             "Write a member of a phantom family instead: dome | lobes (with --member-seed)")
          ->check(CLI::IsMember({"dome", "lobes"}));
  CLI::Option* seed =
      cmd->add_option("--member-seed", args->member_seed,
                      "The member's seed (>= 1; odd seeds are the held-out half)")
          ->check(CLI::Range(std::uint64_t{1}, std::numeric_limits<std::uint64_t>::max() / 2));
  CLI::Option* first =
      cmd->add_option("--family-first", args->family_first,
                      "The family's first seed (the member's place in it is the seed's distance "
                      "from it); default: the hundred's, 1, 101, ..., 1001, ...")
          ->check(CLI::Range(std::uint64_t{1}, std::numeric_limits<std::uint64_t>::max() / 2));
  family->needs(seed);
  seed->needs(family);
  first->needs(family);
  for (CLI::Option* s : single) family->excludes(s);
  return [args, &global, cmd]() -> int {
    if (!cmd->parsed()) return -1;
    return args->family.empty() ? run_single(*args, global) : run_member(*args, global);
  };
}

}  // namespace vfreg::cli
