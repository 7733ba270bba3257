// vfreg register: CPD between two point files, in process.

#include <cmath>
#include <memory>
#include <sstream>

#include "backend.hpp"
#include "commands.hpp"
#include "fit_check_output.hpp"
#include "progress_bar.hpp"
#include "vfreg/geometry/io/io.hpp"

namespace vfreg::cli {
namespace {

struct RegisterArgs {
  std::string fixed, moving, out, apply, apply_out, report;
  std::string mode = "nonrigid";
  std::string solver = "auto";
  double w = 0.1, beta = 20.0, lambda = 10.0, tolerance = 1e-6;  // DReg's defaults
  int max_iterations = 150, rank = 0;
  int stop_after = 0;   // end after this many iterations, both stages counted (0: run to the end)
  bool strict = false;  // exit kSuspect for a suspect result
};

geometry::PointSet read_points(const std::string& path, const char* what) {
  try {
    return geometry::read_point_set(path);
  } catch (const std::exception& e) {
    throw Failure{kBadInput, std::string(what) + ": " + e.what()};
  }
}

void write_points(const std::string& path, const geometry::Points& points) {
  try {
    geometry::write_point_set(path, {points, {}});
  } catch (const std::exception& e) {
    throw Failure{kBadInput, e.what()};
  }
}

nlohmann::json stats_json(const registration::RegistrationResult& r) {
  const auto& s = r.stats;
  return {{"iterations", s.iterations},
          {"truncated_iterations", s.truncated_iterations},
          {"sigma2", s.sigma2},
          {"sigma_mm", std::sqrt(s.sigma2)},
          {"objective", s.objective},
          {"termination", registration::to_string(s.termination)},
          {"solver", s.solver},
          {"rank", s.rank},
          {"pairs", s.pairs},
          {"seconds",
           {{"setup", s.seconds_setup},
            {"estep", s.seconds_estep},
            {"mstep", s.seconds_mstep},
            {"total", s.seconds_total}}},
          {"transform", r.transform.kind()}};
}

int run(const RegisterArgs& a, const GlobalOptions& g) {
  if (!a.apply.empty() && a.apply_out.empty()) throw Failure{kUsage, "--apply needs --apply-out"};
  if (a.stop_after > 0 && !g.server.empty())  // a cancelled call returns no result over the wire
    throw Failure{kUsage, "--stop-after runs in process only (leave out --server)"};
  const geometry::PointSet X = read_points(a.fixed, "--fixed");
  const geometry::PointSet Y = read_points(a.moving, "--moving");
  geometry::PointSet Z;
  if (!a.apply.empty()) Z = read_points(a.apply, "--apply");
  const auto backend = make_backend(g);
  ProgressBar bar("register " + a.mode, a.max_iterations, g.quiet || g.json);
  registration::ModeOptions o;
  o.mode = registration::parse_mode(a.mode);
  o.w = a.w, o.max_iterations = a.max_iterations, o.tolerance = a.tolerance, o.beta_mm = a.beta,
  o.lambda = a.lambda, o.solver = registration::parse_solver(a.solver), o.rank = a.rank;
  // --stop-after: the state after iteration K, as in the paper's Fig. 16 sequence.
  std::string stage;  // where the last iteration ran (DReg's stages)
  o.progress = [&a, &stage, inner = bar.callback()](const registration::IterationInfo& i) {
    stage = i.stage;
    if (inner && !inner(i)) return false;
    return !(a.stop_after > 0 && i.iteration >= a.stop_after);
  };
  const registration::RegistrationResult r = backend->register_points(X, Y, o);
  geometry::Points applied;
  if (!a.apply.empty()) applied = backend->apply(r.transform, Z.points);
  write_points(a.out, r.moved);
  if (!a.apply.empty()) write_points(a.apply_out, applied);
  nlohmann::json report = {{"command", "register"},
                           {"mode", a.mode},
                           {"fixed", a.fixed},
                           {"moving", a.moving},
                           {"out", a.out},
                           {"fixed_points", X.size()},
                           {"moving_points", Y.size()},
                           {"stats", stats_json(r)},
                           {"fit_check", fit_check_json(r.fit_check)}};
  if (a.mode == "nonrigid")
    report["options"] = {
        {"w", a.w}, {"beta_mm", a.beta}, {"lambda", a.lambda}, {"solver", a.solver}};
  if (a.stop_after > 0) report["stop_after"] = a.stop_after;
  if (!stage.empty()) report["last_stage"] = stage;
  if (!a.apply.empty())
    report["applied"] = {{"in", a.apply}, {"out", a.apply_out}, {"points", Z.size()}};
  write_report(a.report, report);
  std::ostringstream summary;
  summary << "registered " << Y.size() << " model points onto " << X.size() << " data points ("
          << a.mode << ", " << r.stats.solver << "): " << r.stats.iterations
          << " iterations, sigma " << std::sqrt(r.stats.sigma2) << " mm, " << r.stats.seconds_total
          << " s, " << registration::to_string(r.stats.termination) << "\n"
          << "  " << fit_check_line(r.fit_check, "model") << "  moved model -> " << a.out << "\n";
  if (!a.apply.empty())
    summary << "  " << Z.size() << " points of " << a.apply << " warped -> " << a.apply_out << "\n";
  emit(g, report, summary.str());
  const bool stopped = a.stop_after > 0 && r.stats.iterations >= a.stop_after;
  if (r.stats.termination == registration::Termination::cancelled && !stopped)
    return kRegistrationFailed;
  return strict_code(a.strict, r.fit_check);
}

}  // namespace

Run add_register(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<RegisterArgs>();
  CLI::App* cmd = app.add_subcommand(
      "register", "Register a moving point set onto a fixed one (CPD), in process");
  cmd->add_option("--fixed", args->fixed,
                  "The data X (exploration scan): .xyz .csv .txt .ply .stl .obj .mrk.json")
      ->required();
  cmd->add_option("--moving", args->moving, "The model Y to move onto X")->required();
  cmd->add_option("--out", args->out, "Where to write T(Y)")->required();
  cmd->add_option("--mode", args->mode,
                  "rigid, affine or nonrigid (DReg: rigid stage, then nonrigid)")
      ->check(CLI::IsMember({"rigid", "affine", "nonrigid"}));
  cmd->add_option("--w", args->w, "Outlier weight in [0, 1)")->check(CLI::Range(0.0, 0.999999));
  cmd->add_option("--beta", args->beta, "Nonrigid kernel width, mm")->check(CLI::PositiveNumber);
  cmd->add_option("--lambda", args->lambda, "Nonrigid smoothness weight")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-iterations", args->max_iterations, "EM iterations at most per stage")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--stop-after", args->stop_after,
                  "End after this many EM iterations, both stages counted (the registration as it "
                  "stands then)")
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--tolerance", args->tolerance,
                  "Stop when the objective changes by less than this, relative")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--solver", args->solver, "Nonrigid solver")
      ->check(CLI::IsMember({"auto", "dense", "lowrank", "sparse"}));
  cmd->add_option("--rank", args->rank, "Low-rank K (0: automatic)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--apply", args->apply,
                  "Also warp these points (e.g. the VF curve) with the result");
  cmd->add_option("--apply-out", args->apply_out, "Where to write the warped --apply points");
  cmd->add_option("--report", args->report, "Write a JSON report here");
  cmd->add_flag("--strict", args->strict,
                "Exit 7 when the result's fit check says suspect (every output written first)");
  return [args, &global, cmd]() -> int { return cmd->parsed() ? run(*args, global) : -1; };
}

}  // namespace vfreg::cli
