// vfreg eval curve: the VF curve registration error ε_o of eq. 5.
// vfreg eval fit: the ground truth's curve-fit residual ε_gt (section 4.3).

#include <memory>
#include <sstream>

#include "commands.hpp"
#include "vfreg/fixture/metrics.hpp"
#include "vfreg/geometry/bernstein.hpp"
#include "vfreg/geometry/io/io.hpp"

namespace vfreg::cli {
namespace {

struct EvalArgs {
  std::string curve, truth, report, per_sample;
};

struct FitArgs {
  std::string points, out_curve, report;
  int degree = 10;
  double spacing = 0.5;  // mm between the written curve's samples
};

geometry::Points read(const std::string& path, const char* what) {
  try {
    return geometry::read_curve(path);
  } catch (const std::exception& e) {
    throw Failure{kBadInput, std::string(what) + ": " + e.what()};
  }
}

int run(const EvalArgs& a, const GlobalOptions& g) {
  const geometry::Points curve = read(a.curve, "--curve"), truth = read(a.truth, "--truth");
  if (truth.rows() < 2) throw Failure{kBadInput, "--truth: a curve needs at least 2 points"};
  if (curve.rows() == 0) throw Failure{kBadInput, "--curve: the curve is empty"};
  const fixture::CurveError e = fixture::curve_error(curve, truth);  // eq. 5
  const Eigen::VectorXd& err = e.per_sample;
  const double rms = e.rms;
  nlohmann::json report = {{"command", "eval curve"}, {"curve", a.curve},        {"truth", a.truth},
                           {"samples", err.size()},   {"eps_o_mm", rms},         {"rms_mm", rms},
                           {"mean_mm", err.mean()},   {"max_mm", err.maxCoeff()}};
  if (!a.per_sample.empty()) {
    try {
      geometry::Points rows(curve.rows(), 3);
      rows.col(0) =
          Eigen::VectorXd::LinSpaced(curve.rows(), 0, static_cast<double>(curve.rows() - 1));
      rows.col(1) = err;
      rows.col(2).setZero();
      geometry::write_point_set(a.per_sample, {rows, {}});
    } catch (const std::exception& e) {
      throw Failure{kBadInput, e.what()};
    }
    report["per_sample"] = a.per_sample;
  }
  write_report(a.report, report);
  std::ostringstream summary;
  summary << "eps_o = " << rms << " mm over " << err.size() << " samples (mean " << err.mean()
          << ", max " << err.maxCoeff() << " mm)\n";
  emit(g, report, summary.str());
  return kOk;
}

// ε_gt: the digitized ground truth fitted as the model's curve is (degree-10 Bernstein), and the
// RMS of the points to the fit.
int run_fit(const FitArgs& a, const GlobalOptions& g) {
  const geometry::Points points = read(a.points, "--points");
  const geometry::BernsteinFit fit = [&] {
    try {
      return geometry::fit_bernstein(points, {.degree = a.degree});
    } catch (const std::invalid_argument& e) {
      throw Failure{kBadInput, "--points " + a.points + ": " + e.what()};
    }
  }();
  if (!a.out_curve.empty()) {
    try {
      geometry::write_curve(a.out_curve, geometry::resample_arc_length(fit.curve, a.spacing));
    } catch (const std::exception& e) {
      throw Failure{kBadInput, e.what()};
    }
  }
  nlohmann::json report = {{"command", "eval fit"}, {"points", a.points},
                           {"samples", points.rows()}, {"degree", a.degree},
                           {"eps_gt_mm", fit.rms},     {"iterations", fit.iterations}};
  if (!a.out_curve.empty()) report["out_curve"] = a.out_curve;
  write_report(a.report, report);
  std::ostringstream summary;
  summary << "eps_gt = " << fit.rms << " mm (" << points.rows() << " points, degree " << a.degree
          << " Bernstein fit)\n";
  emit(g, report, summary.str());
  return kOk;
}

}  // namespace

Run add_eval(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<EvalArgs>();
  CLI::App* eval = app.add_subcommand("eval", "Evaluate registration results");
  CLI::App* cmd =
      eval->add_subcommand("curve", "VF curve error eps_o (eq. 5) against a ground-truth curve");
  eval->require_subcommand(1);
  cmd->add_option("--curve", args->curve, "The updated VF curve")->required();
  cmd->add_option("--truth", args->truth, "The ground-truth curve (dense polyline)")->required();
  cmd->add_option("--report", args->report, "Write a JSON report here");
  cmd->add_option("--per-sample", args->per_sample,
                  "Write each sample's error here (index, error_mm, 0)");
  auto fit_args = std::make_shared<FitArgs>();
  CLI::App* fit = eval->add_subcommand(
      "fit", "Curve-fit residual eps_gt of digitized ground-truth points (section 4.3)");
  fit->add_option("--points", fit_args->points, "The digitized points, in order along the curve")
      ->required();
  fit->add_option("--degree", fit_args->degree, "Bernstein degree")->check(CLI::Range(1, 30));
  fit->add_option("--out-curve", fit_args->out_curve, "Write the fitted curve here");
  fit->add_option("--spacing", fit_args->spacing, "Sample spacing of --out-curve, mm")
      ->check(CLI::PositiveNumber);
  fit->add_option("--report", fit_args->report, "Write a JSON report here");
  return [args, fit_args, &global, cmd, fit]() -> int {
    if (cmd->parsed()) return run(*args, global);
    if (fit->parsed()) return run_fit(*fit_args, global);
    return -1;
  };
}

}  // namespace vfreg::cli
