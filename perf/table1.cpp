// A Table 1 of the paper in simulation: the VF curve error ε_o (eq. 5) after the full section-4
// pipeline (a-priori model from the laser scan, then the update), for a robot exploration and for
// a dense laser scan of the deformed phantom, over deformation sizes and noise levels.
// Usage: table1 [seeds] [bend=MM] [bend_lambda=L] [row=N] [coverage=SIGMAS] [update_coverage=SIGMAS]
//   (bend, bend_lambda: DReg's bending stage for T1 and T2, unset: the defaults; row: that row alone;
//    coverage: DReg's coverage radius for T1 and T2, update_coverage: for T2 alone)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/model.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/phantom/phantom.hpp"

using namespace vfreg;

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 3;
  fixture::ModelOptions mo;
  fixture::UpdateOptions uo;
  int only_row = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    const std::string k = a.substr(0, eq);
    const double v = eq == std::string::npos ? 0.0 : std::atof(a.c_str() + eq + 1);
    if (k == "bend") mo.dreg.bend_beta_mm = uo.dreg.bend_beta_mm = v;
    else if (k == "bend_lambda") mo.dreg.bend_lambda = uo.dreg.bend_lambda = v;
    else if (k == "row") only_row = static_cast<int>(v);
    else if (k == "coverage") mo.dreg.coverage_sigmas = uo.dreg.coverage_sigmas = v;
    else if (k == "update_coverage") uo.dreg.coverage_sigmas = v;
    else {
      std::fprintf(stderr, "table1: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  std::printf("DReg bending stage: %.0f mm (0: off), λ %.2f\n\n", uo.dreg.bend_beta_mm,
              uo.dreg.bend_lambda);
  struct Row {
    double bend, translation, rotation, noise;
  };
  const Row rows[] = {{1, 5, 5, 0.3},   {3, 10, 15, 0.1}, {3, 10, 15, 0.3},
                      {3, 10, 15, 0.5}, {5, 10, 15, 0.3}, {3, 20, 20, 0.3}};
  std::printf(
      "| bend mm | rigid motion | noise mm | exploration eps_o mm | laser scan eps_o mm | planned "
      "curve mm |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  int row = 0;
  for (const Row& r : rows) {
    if (only_row > 0 && ++row != only_row) continue;
    double explore = 0, laser = 0, before = 0;
    for (int s = 1; s <= seeds; ++s) {
      phantom::PhantomOptions o;
      o.seed = static_cast<std::uint64_t>(s);
      o.bend_mm = r.bend, o.translation_mm = r.translation, o.rotation_deg = r.rotation,
      o.exploration_noise_mm = r.noise;
      const phantom::Phantom ph = phantom::make_phantom(o);
      const fixture::AprioriModel model =
          fixture::build_model(ph.model, ph.curve_digitized, &ph.laser_scan, mo);
      const auto scan = phantom::deformed_laser_scan(ph, 20000, 0.1, o.seed + 100);
      explore += fixture::curve_error(fixture::update_fixture(model, ph.exploration, 1, uo).curve,
                                      ph.curve_deformed)
                     .rms;
      laser +=
          fixture::curve_error(fixture::update_fixture(model, scan, 1, uo).curve, ph.curve_deformed)
              .rms;
      before += fixture::curve_error(model.curve, ph.curve_deformed).rms;
    }
    std::printf("| %.0f | %.0f° / %.0f mm | %.1f | %.3f | %.3f | %.2f |\n", r.bend, r.rotation,
                r.translation, r.noise, explore / seeds, laser / seeds, before / seeds);
  }
  return 0;
}
