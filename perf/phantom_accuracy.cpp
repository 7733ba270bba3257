// Accuracy on the phantom ("do not slide"): RMS of |T(y_m) − true(y_m)| over the model points in
// the explored region (and over its inner part, 7 mm in from the scan's edge), and the VF curve
// error ε_o of eq. 5 on the explored part of the curve, for each registration path.
// Usage: phantom_accuracy [seed [bend_mm [outlier_fraction [noise_mm [line_spacing_mm]]]]]
#include <cstdio>
#include <cstdlib>

#include "vfreg/geometry/kdtree.hpp"
#include "vfreg/geometry/polyline.hpp"
#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/phantom.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/deformable.hpp"

using namespace vfreg;
using geometry::Points;

int main(int argc, char** argv) {
  phantom::PhantomOptions po;
  if (argc > 1) po.seed = std::strtoull(argv[1], nullptr, 10);
  if (argc > 2) po.bend_mm = std::atof(argv[2]);
  if (argc > 3) po.outlier_fraction = std::atof(argv[3]);
  if (argc > 4) po.exploration_noise_mm = std::atof(argv[4]);
  if (argc > 5) po.line_spacing_mm = std::atof(argv[5]);
  const phantom::Phantom ph = phantom::make_phantom(po);
  const geometry::PointSet Pa = geometry::sample_surface(ph.model, {.spacing = 1.5, .seed = 3});
  const Points truth = ph.deform(Pa.points);
  const geometry::KdTree explored(Points(ph.exploration.points.topRows(ph.exploration_inliers)));
  std::vector<Eigen::Index> region, inner;
  for (Eigen::Index m = 0; m < truth.rows(); ++m) {
    if (explored.nearest(truth.row(m).transpose()).distance2 >= 4.0) continue;
    region.push_back(m);
    if (std::abs(Pa.points(m, 0)) < 0.5 * po.explore_x_mm - 7 &&
        std::abs(Pa.points(m, 1)) < 0.5 * po.explore_y_mm - 7) {
      inner.push_back(m);
    }
  }
  std::printf(
      "phantom seed %llu, bend %.1f mm: model %ld points, exploration %ld (+%ld outliers), %zu "
      "model points "
      "in the explored region (%zu inner)\n",
      static_cast<unsigned long long>(po.seed), po.bend_mm, static_cast<long>(Pa.size()),
      static_cast<long>(ph.exploration_inliers),
      static_cast<long>(ph.exploration.size() - ph.exploration_inliers), region.size(),
      inner.size());
  auto rms_over = [&](const Points& moved, const std::vector<Eigen::Index>& rows) {
    double s = 0;
    for (Eigen::Index m : rows) s += (moved.row(m) - truth.row(m)).squaredNorm();
    return std::sqrt(s / static_cast<double>(std::max<size_t>(rows.size(), 1)));
  };
  auto report = [&](const char* name, const registration::RegistrationResult& r) {
    const Points moved = r.transform.apply(Pa.points);
    const Points c = r.transform.apply(ph.curve_model);
    double e = 0;
    int count = 0;
    for (Eigen::Index i = 0; i < c.rows(); i += 10) {
      if (explored.nearest(ph.curve_deformed.row(i).transpose()).distance2 > 4.0) continue;
      e += std::pow(
          geometry::closest_point_on_polyline(ph.curve_deformed, c.row(i).transpose()).distance, 2);
      ++count;
    }
    std::printf(
        "  %-26s region RMS %.3f mm  inner %.3f mm  curve eps_o %.3f mm  iterations %3d  %.2f s\n",
        name, rms_over(moved, region), rms_over(moved, inner), std::sqrt(e / std::max(count, 1)),
        r.stats.iterations, r.stats.seconds_total);
  };
  report("rigid CPD", registration::register_rigid(ph.exploration.points, Pa.points, {}));
  report("nonrigid CPD (textbook)",
         registration::register_nonrigid(ph.exploration.points, Pa.points, {}));
  report("deformable (vfreg DReg)", registration::register_deformable(ph.exploration, Pa, {}));
  return 0;
}
