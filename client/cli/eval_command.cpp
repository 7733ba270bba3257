// vfreg eval curve: the VF curve registration error ε_o of eq. 5.

#include <memory>
#include <sstream>

#include "commands.hpp"
#include "vfreg/fixture/metrics.hpp"
#include "vfreg/geometry/io/io.hpp"

namespace vfreg::cli {
namespace {

struct EvalArgs {
  std::string curve, truth, report, per_sample;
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
  return [args, &global, cmd]() -> int { return cmd->parsed() ? run(*args, global) : -1; };
}

}  // namespace vfreg::cli
