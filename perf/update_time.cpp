// Time of one fixture update (section 4.2) at the sizes: P_a of N points against a scan of
// N points of the moved, bent phantom, as the server runs it (both fields, the estimate) and with
// the second, wide-field run switched off — interleaved, so their ratio is from one run.
// `provisional`: updates while scanning (issue 29) on the phantom's raster exploration, a batch
// every quarter of its lines, each a provisional update warm-started from the one before, against
// a full update of the whole scan (provisional_time.hpp).
//
//   update_time [repetitions=3] [bend=MM]   (bend: DReg's bend_beta_mm; unset: the default)
//   update_time provisional [repetitions=3]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "provisional_time.hpp"
#include "vfreg/fixture/metrics.hpp"
#include "vfreg/fixture/model.hpp"
#include "vfreg/fixture/update.hpp"
#include "vfreg/phantom/phantom.hpp"

using namespace vfreg;

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "provisional")
    return perf::provisional_time(argc > 2 ? std::max(1, std::atoi(argv[2])) : 3);
  const int reps = argc > 1 ? std::max(1, std::atoi(argv[1])) : 3;
  double bend = registration::DeformableOptions{}.bend_beta_mm;
  if (argc > 2) {
    if (std::string(argv[2]).rfind("bend=", 0) != 0) {
      std::fprintf(stderr, "update_time: unknown argument %s\n", argv[2]);
      return 2;
    }
    bend = std::atof(argv[2] + 5);
  }
  std::printf("DReg bending stage: %.0f mm (0: off)\n\n", bend);
  std::printf(
      "| points (P_a × scan) | update, both fields s | narrow field alone s | ratio | "
      "eps_o both / alone mm |\n| --- | --- | --- | --- | --- |\n");
  for (const Eigen::Index n : {Eigen::Index{5000}, Eigen::Index{20000}}) {
    phantom::PhantomOptions po;
    po.laser_points = 1000;  // T1 is not timed here
    const phantom::Phantom ph = phantom::make_phantom(po);
    fixture::ModelOptions mo;
    mo.sample_count = n;
    const fixture::AprioriModel model = fixture::build_model(ph.model, ph.curve_model, nullptr, mo);
    const geometry::PointSet scan = phantom::deformed_laser_scan(ph, n, 0.3, 7);
    fixture::UpdateOptions both, alone;
    alone.wide_beta_mm = 0.0;
    both.dreg.bend_beta_mm = alone.dreg.bend_beta_mm = bend;
    std::vector<double> tb, ta;
    double eb = 0, ea = 0;
    for (int r = 0; r < reps; ++r) {
      for (int which = 0; which < 2; ++which) {
        const auto t0 = std::chrono::steady_clock::now();
        const fixture::FixtureVersion v =
            fixture::update_fixture(model, scan, 1, which ? alone : both);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        (which ? ta : tb).push_back(s);
        (which ? ea : eb) = fixture::curve_error(v.curve, ph.curve_deformed).rms;
      }
    }
    std::sort(tb.begin(), tb.end());
    std::sort(ta.begin(), ta.end());
    const double mb = tb[tb.size() / 2], ma = ta[ta.size() / 2];
    std::printf("| %ld × %ld | %.3f | %.3f | %.2f | %.3f / %.3f |\n",
                static_cast<long>(model.points.size()), static_cast<long>(scan.size()), mb, ma,
                mb / ma, eb, ea);
    std::fflush(stdout);
  }
  return 0;
}
