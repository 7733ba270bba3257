// vfreg fixture: update a model's VF from an exploration scan (section 4.2), fetch versions, and
// watch for new ones.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <vector>

#include "backend.hpp"
#include "commands.hpp"
#include "fit_check_output.hpp"
#include "progress_bar.hpp"
#include "vfreg/fixture/metrics.hpp"
#include "vfreg/geometry/io/io.hpp"

namespace vfreg::cli {
namespace {

struct FixtureArgs {
  std::string name, scan, out_curve, out_mesh, out_confidence, report;
  int version = 0;
  int after = 0, count = 0;  // watch
  bool strict = false;       // update: exit kSuspect for a suspect version
  bool provisional = false;  // update: a batch of an exploration under way (issue 29)
};

// Writes through a temporary beside the target, so a reader never sees half a file.
template <class Write>
void write_atomically(const std::string& path, Write&& write) {
  const std::filesystem::path p(path);
  const std::filesystem::path tmp =
      p.parent_path() / (".tmp-" + p.stem().string() + p.extension().string());
  write(tmp);
  std::filesystem::rename(tmp, p);
}

void write_outputs(const FixtureArgs& a, const fixture::FixtureVersion& v) {
  try {
    if (!a.out_curve.empty())
      write_atomically(a.out_curve, [&](const auto& p) { geometry::write_curve(p, v.curve); });
    if (!a.out_mesh.empty())
      write_atomically(a.out_mesh, [&](const auto& p) { geometry::write_mesh(p, v.mesh); });
    if (!a.out_confidence.empty()) {
      if (v.curve_confidence_mm.size() != v.curve.rows()) {
        throw Failure{kBadInput, "--out-confidence: fixture version " + std::to_string(v.version) +
                                     " has no error estimate (stored before vfreg made them)"};
      }
      write_atomically(a.out_confidence, [&](const std::filesystem::path& p) {
        std::ofstream out(p);  // one estimated error (mm) per curve sample, --out-curve's order
        char line[32];
        for (Eigen::Index i = 0; i < v.curve_confidence_mm.size(); ++i) {
          std::snprintf(line, sizeof line, "%.4f\n", v.curve_confidence_mm[i]);
          out << line;
        }
        out.flush();
        if (!out) throw std::runtime_error(p.string() + ": cannot write");
      });
    }
  } catch (const std::exception& e) {
    throw Failure{kBadInput, e.what()};
  }
}

double median_of(const Eigen::VectorXd& v) {
  return fixture::median(std::vector<double>(v.data(), v.data() + v.size()));
}

nlohmann::json version_json(const std::string& name, const fixture::FixtureVersion& v) {
  nlohmann::json j = {{"model", name},
                      {"version", v.version},
                      {"curve_points", v.curve.rows()},
                      {"points", v.points.size()},
                      {"stats",
                       {{"iterations", v.stats.iterations},
                        {"sigma2", v.stats.sigma2},
                        {"solver", v.stats.solver},
                        {"seconds", v.stats.seconds_total}}},
                      {"fit_check", fit_check_json(v.fit_check)},
                      {"provisional", v.provisional}};
  if (v.curve_confidence_mm.size() > 0) {  // each curve sample's estimated error, in its order
    const Eigen::VectorXd& c = v.curve_confidence_mm;
    j["confidence"] = {{"curve_mm", std::vector<double>(c.data(), c.data() + c.size())},
                       {"curve_median_mm", median_of(c)},
                       {"curve_max_mm", c.maxCoeff()}};
  }
  return j;
}

// The estimate's median and worst, where the version has one.
std::string confidence_text(const fixture::FixtureVersion& v) {
  if (v.curve_confidence_mm.size() == 0) return "";
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << ", estimated error median " << median_of(v.curve_confidence_mm) << " mm, max "
    << v.curve_confidence_mm.maxCoeff() << " mm";
  return s.str();
}

// "version 3" or "version 3 (provisional)".
std::string version_text(const fixture::FixtureVersion& v) {
  return "version " + std::to_string(v.version) + (v.provisional ? " (provisional)" : "");
}

std::string version_line(const std::string& name, const fixture::FixtureVersion& v) {
  std::ostringstream s;
  s << "model '" << name << "' fixture " << version_text(v) << ": VF curve " << v.curve.rows()
    << " samples" << confidence_text(v) << "\n";
  return s.str();
}

int update(const FixtureArgs& a, const GlobalOptions& g) {
  require_model_name(a.name);
  geometry::PointSet scan;
  try {
    scan = geometry::read_point_set(a.scan);
  } catch (const std::exception& e) {
    throw Failure{kBadInput, std::string("--scan: ") + e.what()};
  }
  const auto backend = make_backend(g);
  ProgressBar bar("fixture " + a.name, 150, g.quiet || g.json);
  const fixture::FixtureVersion v =
      backend->update_fixture(a.name, scan, bar.callback(), {.provisional = a.provisional});
  write_outputs(a, v);
  nlohmann::json report = version_json(a.name, v);
  report["command"] = "fixture update";
  report["scan_points"] = scan.size();
  write_report(a.report, report);
  std::ostringstream s;
  s << "model '" << a.name << "' fixture " << version_text(v) << ": " << v.stats.iterations
    << " iterations, sigma " << std::sqrt(v.stats.sigma2) << " mm, " << v.stats.seconds_total
    << " s" << confidence_text(v) << "\n";
  s << "  " << fit_check_line(v.fit_check, "curve");
  if (!a.out_curve.empty()) s << "  updated VF curve -> " << a.out_curve << "\n";
  if (!a.out_mesh.empty()) s << "  updated mesh -> " << a.out_mesh << "\n";
  if (!a.out_confidence.empty()) s << "  estimated errors -> " << a.out_confidence << "\n";
  emit(g, report, s.str());
  return strict_code(a.strict, v.fit_check);
}

int get(const FixtureArgs& a, const GlobalOptions& g) {
  require_model_name(a.name);
  const fixture::FixtureVersion v = make_backend(g)->get_fixture(a.name, a.version);
  write_outputs(a, v);
  nlohmann::json report = version_json(a.name, v);
  report["command"] = "fixture get";
  emit(g, report, version_line(a.name, v) + "  " + fit_check_line(v.fit_check, "curve"));
  return kOk;
}

// One line (or one compact JSON object) per version as it arrives; --out-curve/--out-mesh/
// --out-confidence are replaced atomically by each. Runs until interrupted, or --count versions.
int watch(const FixtureArgs& a, const GlobalOptions& g) {
  require_model_name(a.name);
  int seen = 0;
  make_backend(g)->watch(a.name, a.after, [&](const fixture::FixtureVersion& v) {
    write_outputs(a, v);
    if (g.json) {
      nlohmann::json report = version_json(a.name, v);
      report["command"] = "fixture watch";
      std::cout << report.dump() << std::endl;
    } else if (!g.quiet) {
      std::cout << version_line(a.name, v) << "  " << fit_check_line(v.fit_check, "curve")
                << std::flush;
    }
    return a.count == 0 || ++seen < a.count;
  });
  return kOk;
}

}  // namespace

Run add_fixture(CLI::App& app, const GlobalOptions& global) {
  auto args = std::make_shared<FixtureArgs>();
  CLI::App* fixture = app.add_subcommand("fixture", "Virtual fixtures of stored models");
  CLI::App* u = fixture->add_subcommand(
      "update", "Register the model onto an exploration scan: a new fixture version");
  u->add_option("NAME", args->name, "Model name")->required();
  u->add_option("--scan", args->scan,
                "The robot's exploration points (with normals where the format has them)")
      ->required();
  CLI::App* gcmd = fixture->add_subcommand("get", "Fetch a fixture version");
  gcmd->add_option("NAME", args->name, "Model name")->required();
  gcmd->add_option("--version", args->version, "Version (default: the latest)")
      ->check(CLI::NonNegativeNumber);
  CLI::App* w = fixture->add_subcommand("watch", "Print each new fixture version as it is made");
  w->add_option("NAME", args->name, "Model name")->required();
  w->add_option("--after", args->after, "Start after this version (default 0: all of them)")
      ->check(CLI::NonNegativeNumber);
  w->add_option("--count", args->count, "Stop after this many versions (default: never)")
      ->check(CLI::NonNegativeNumber);
  for (CLI::App* c : {u, gcmd, w}) {
    c->add_option("--out-curve", args->out_curve, "Write the VF curve here");
    c->add_option("--out-mesh", args->out_mesh, "Write the warped mesh here");
    c->add_option("--out-confidence", args->out_confidence,
                  "Write each curve sample's estimated error here (mm, one per line, in "
                  "--out-curve's order)");
  }
  u->add_option("--report", args->report, "Write a JSON report here");
  u->add_flag("--provisional", args->provisional,
              "A batch of an exploration still under way (the scan: every contact so far): a "
              "lighter update, warm-started through a server from its last provisional version, "
              "marked provisional; the final update, without it, is the one that counts");
  u->add_flag("--strict", args->strict,
              "Exit 7 when the new version's fit check says suspect (every output written first)");
  fixture->require_subcommand(1);  // after the children: they would inherit it
  return [args, &global, u, gcmd, w]() -> int {
    if (u->parsed()) return update(*args, global);
    if (gcmd->parsed()) return get(*args, global);
    if (w->parsed()) return watch(*args, global);
    return -1;
  };
}

}  // namespace vfreg::cli
