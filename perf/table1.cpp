// A Table 1 of the paper in simulation: the VF curve error ε_o (eq. 5) after the full section-4
// pipeline (a-priori model from the laser scan, then the update), for a robot exploration and for
// a dense laser scan of the deformed phantom, over deformation sizes and noise levels.
// Usage: table1 [seeds]
#include <cstdio>
#include <cstdlib>

#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/model.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/phantom/phantom.hpp"

using namespace vfreg;

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 3;
  struct Row {
    double bend, translation, rotation, noise;
  };
  const Row rows[] = {{1, 5, 5, 0.3},   {3, 10, 15, 0.1}, {3, 10, 15, 0.3},
                      {3, 10, 15, 0.5}, {5, 10, 15, 0.3}, {3, 20, 20, 0.3}};
  std::printf(
      "| bend mm | rigid motion | noise mm | exploration eps_o mm | laser scan eps_o mm | planned "
      "curve mm |\n");
  std::printf("| --- | --- | --- | --- | --- | --- |\n");
  for (const Row& r : rows) {
    double explore = 0, laser = 0, before = 0;
    for (int s = 1; s <= seeds; ++s) {
      phantom::PhantomOptions o;
      o.seed = static_cast<std::uint64_t>(s);
      o.bend_mm = r.bend, o.translation_mm = r.translation, o.rotation_deg = r.rotation,
      o.exploration_noise_mm = r.noise;
      const phantom::Phantom ph = phantom::make_phantom(o);
      const fixture::AprioriModel model =
          fixture::build_model(ph.model, ph.curve_digitized, &ph.laser_scan);
      const auto scan = phantom::deformed_laser_scan(ph, 20000, 0.1, o.seed + 100);
      explore += fixture::curve_error(fixture::update_fixture(model, ph.exploration, 1).curve,
                                      ph.curve_deformed)
                     .rms;
      laser +=
          fixture::curve_error(fixture::update_fixture(model, scan, 1).curve, ph.curve_deformed)
              .rms;
      before += fixture::curve_error(model.curve, ph.curve_deformed).rms;
    }
    std::printf("| %.0f | %.0f° / %.0f mm | %.1f | %.3f | %.3f | %.2f |\n", r.bend, r.rotation,
                r.translation, r.noise, explore / seeds, laser / seeds, before / seeds);
  }
  return 0;
}
