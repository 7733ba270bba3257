// vfreg fixture: update a model's VF from an exploration scan (section 4.2), and fetch versions.

#include <memory>
#include <sstream>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vfreg/fixture/model_store.hpp"
#include "vfreg/geometry/io/io.hpp"
#include "vfreg/registration/errors.hpp"

namespace vfreg::cli {
namespace {

struct FixtureArgs {
  std::string name, scan, out_curve, out_mesh, report;
  int version = 0;
};

void write_outputs(const FixtureArgs& a, const fixture::FixtureVersion& v) {
  try {
    if (!a.out_curve.empty()) geometry::write_curve(a.out_curve, v.curve);
    if (!a.out_mesh.empty()) geometry::write_mesh(a.out_mesh, v.mesh);
  } catch (const std::exception& e) {
    throw Failure{kBadInput, e.what()};
  }
}

nlohmann::json version_json(const std::string& name, const fixture::FixtureVersion& v) {
  return {{"model", name},
          {"version", v.version},
          {"curve_points", v.curve.rows()},
          {"points", v.points.size()},
          {"stats",
           {{"iterations", v.stats.iterations},
            {"sigma2", v.stats.sigma2},
            {"solver", v.stats.solver},
            {"seconds", v.stats.seconds_total}}}};
}

int update(const FixtureArgs& a, const GlobalOptions& g) {
  fixture::ModelStore store(store_path(g));
  fixture::AprioriModel model;
  geometry::PointSet scan;
  try {
    model = store.model(a.name);
  } catch (const fixture::StoreError& e) {
    throw Failure{kBadInput, e.what()};
  }
  try {
    scan = geometry::read_point_set(a.scan);
  } catch (const std::exception& e) {
    throw Failure{kBadInput, std::string("--scan: ") + e.what()};
  }
  fixture::UpdateOptions o;
  ProgressBar bar("fixture " + a.name, 150, g.quiet || g.json);
  o.dreg.progress = bar.callback();
  fixture::FixtureVersion v;
  try {
    v = fixture::update_fixture(model, scan, 0, o);
  } catch (const registration::RegistrationError& e) {
    throw Failure{kRegistrationFailed, std::string("registration failed: ") + e.what()};
  }
  v.version = store.add_version(a.name, v);
  write_outputs(a, v);
  nlohmann::json report = version_json(a.name, v);
  report["command"] = "fixture update";
  report["scan_points"] = scan.size();
  write_report(a.report, report);
  std::ostringstream s;
  s << "model '" << a.name << "' fixture version " << v.version << ": " << v.stats.iterations
    << " iterations, sigma " << std::sqrt(v.stats.sigma2) << " mm, " << v.stats.seconds_total
    << " s\n";
  if (!a.out_curve.empty()) s << "  updated VF curve -> " << a.out_curve << "\n";
  if (!a.out_mesh.empty()) s << "  updated mesh -> " << a.out_mesh << "\n";
  emit(g, report, s.str());
  return kOk;
}

int get(const FixtureArgs& a, const GlobalOptions& g) {
  fixture::ModelStore store(store_path(g));
  fixture::FixtureVersion v;
  try {
    v = store.version(a.name, a.version);
  } catch (const fixture::StoreError& e) {
    throw Failure{kBadInput, e.what()};
  }
  write_outputs(a, v);
  nlohmann::json report = version_json(a.name, v);
  report["command"] = "fixture get";
  std::ostringstream s;
  s << "model '" << a.name << "' fixture version " << v.version << ": VF curve " << v.curve.rows()
    << " samples\n";
  emit(g, report, s.str());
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
  for (CLI::App* c : {u, gcmd}) {
    c->add_option("--out-curve", args->out_curve, "Write the VF curve here");
    c->add_option("--out-mesh", args->out_mesh, "Write the warped mesh here");
  }
  u->add_option("--report", args->report, "Write a JSON report here");
  fixture->require_subcommand(1);  // after the children: they would inherit it
  return [args, &global, u, gcmd]() -> int {
    if (u->parsed()) return update(*args, global);
    if (gcmd->parsed()) return get(*args, global);
    return -1;
  };
}

}  // namespace vfreg::cli
