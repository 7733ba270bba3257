// vfreg phantom: writes the synthetic organ phantom, its scans and its ground truth.

#include <filesystem>
#include <memory>
#include <sstream>

#include "commands.hpp"
#include "vfreg/geometry/io/io.hpp"
#include "vfreg/geometry/io/markups.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/phantom.hpp"

namespace vfreg::cli {
namespace {

struct PhantomArgs {
  std::string out_dir;
  phantom::PhantomOptions options;
  double model_spacing = 1.5;  // mm between the a-priori model's sample points (P_a)
  double curve_spacing = 0.5;  // mm between the planned curve's samples
};

int run(const PhantomArgs& a, const GlobalOptions& g) {
  phantom::Phantom ph;
  try {
    ph = phantom::make_phantom(a.options);
  } catch (const std::invalid_argument& e) {
    throw Failure{kUsage, e.what()};
  }
  const std::filesystem::path dir(a.out_dir);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Failure{kBadInput, a.out_dir + ": " + ec.message()};
  const geometry::PointSet Pa =
      geometry::sample_surface(ph.model, {.spacing = a.model_spacing, .seed = a.options.seed + 7});
  nlohmann::json files;
  try {
    auto put = [&](const char* key, const std::string& name) {
      files[key] = (dir / name).string();
      return dir / name;
    };
    geometry::write_mesh(put("model_mesh", "model.stl"), ph.model);
    geometry::write_point_set(put("model_points", "model_points.ply"), Pa);
    geometry::write_curve(put("curve_model", "curve_model.csv"),
                          geometry::resample_polyline(ph.curve_model, a.curve_spacing));
    geometry::write_point_set(put("laser_scan", "laser_scan.ply"), ph.laser_scan);
    geometry::write_markups(put("curve_digitized", "curve_digitized.mrk.json"),
                            {ph.curve_digitized, geometry::CoordinateSystem::LPS, "Curve", "VF"});
    geometry::write_point_set(put("exploration", "exploration.ply"), ph.exploration);
    geometry::write_curve(put("curve_truth", "curve_truth.csv"), ph.curve_deformed);
    geometry::write_curve(put("curve_truth_digitized", "curve_truth_digitized.csv"),
                          ph.curve_truth_digitized);
    // The moved tissue itself (what a robot simulator touches) and a dense laser scan of it, the
    // baseline of the paper's Table 1 (CSV: plain columns a plotting script reads as they are).
    geometry::write_mesh(put("tissue_mesh", "tissue.stl"), ph.deformed_mesh());
    geometry::write_point_set(
        put("laser_scan_deformed", "laser_scan_deformed.csv"),
        phantom::deformed_laser_scan(ph, a.options.laser_points, a.options.laser_noise_mm,
                                     a.options.seed + 100));
    geometry::write_point_set(put("model_points_truth", "model_points_truth.ply"),
                              {ph.deform(Pa.points), {}});
  } catch (const std::exception& e) {
    throw Failure{kBadInput, e.what()};
  }
  const auto& o = a.options;
  nlohmann::json report = {{"command", "phantom"},
                           {"out_dir", a.out_dir},
                           {"seed", o.seed},
                           {"files", files},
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
  write_report((dir / "phantom.json").string(), report);
  std::ostringstream summary;
  summary << "phantom (seed " << o.seed << ") written to " << a.out_dir << ": model " << Pa.size()
          << " points, exploration " << ph.exploration.size() << " points ("
          << report["exploration_outliers"] << " outliers), moved " << o.rotation_deg << " deg / "
          << o.translation_mm << " mm and bent " << o.bend_mm << " mm\n";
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
  cmd->add_option("--seed", o.seed, "Random seed: the same seed gives the same phantom");
  cmd->add_option("--bend", o.bend_mm, "Bending of the tissue, mm")->check(CLI::NonNegativeNumber);
  cmd->add_option("--rotation", o.rotation_deg, "Rigid rotation of the tissue, degrees");
  cmd->add_option("--translation", o.translation_mm, "Rigid shift of the tissue, mm");
  cmd->add_option("--noise", o.exploration_noise_mm, "Exploration noise, mm")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--outliers", o.outlier_fraction, "Share of outliers in the exploration")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--explore-x", o.explore_x_mm, "Explored extent along x, mm")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--explore-y", o.explore_y_mm, "Explored extent along y, mm")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--line-spacing", o.line_spacing_mm, "Raster line spacing, mm")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--cell", o.cell_mm, "Resolution of the a-priori mesh, mm")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--laser-points", o.laser_points, "Points of each laser scan")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--model-spacing", args->model_spacing,
                  "Spacing of the model's sample points, mm")
      ->check(CLI::PositiveNumber);
  return [args, &global, cmd]() -> int { return cmd->parsed() ? run(*args, global) : -1; };
}

}  // namespace vfreg::cli
