
#include "vfreg/phantom/phantom.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "scan_noise.hpp"
#include "vfreg/geometry/primitives.hpp"
#include "vfreg/geometry/sampling.hpp"

namespace vfreg::phantom {
namespace {

using detail::gaussian_noise;

double organ_height(double x, double y) {
  // A dome with two ridges and a saddle: features enough that the surface has no sliding symmetry.
  return 12.0 * std::exp(-(x * x / (2.0 * 24.0 * 24.0) + y * y / (2.0 * 17.0 * 17.0))) +
         4.0 * std::sin(x / 6.0) * std::cos(y / 7.0) + 0.02 * x * y / 3.0;
}

// Bending, not sliding: the ends droop, the sides sag and a tool pushes in off-centre, each of
// the order of `a` millimetres and smooth over tens of millimetres.
Vec3 bend(const Vec3& p, double a) {
  const double x = p.x(), y = p.y();
  Vec3 q = p;
  q.z() -= a * (x / 40.0) * (x / 40.0);
  q.z() -= 0.5 * a * (y / 30.0) * (y / 30.0);
  q.z() -= 0.7 * a * std::exp(-((x - 15.0) * (x - 15.0) + (y + 10.0) * (y + 10.0)) / 200.0);
  return q;
}

geometry::Similarity motion(const PhantomOptions& o) {
  geometry::Similarity m;
  m.R = geometry::rotation_about({0.3, -0.2, 1.0}, o.rotation_deg * std::numbers::pi / 180.0);
  m.t = Vec3(0.8, -0.5, 0.33).normalized() * o.translation_mm;
  return m;
}

}  // namespace

double Phantom::height(double x, double y) const {
  return organ_height(x, y);
}

Vec3 Phantom::deform(const Vec3& p) const {
  return motion(options).apply(bend(p, options.bend_mm));
}

Points Phantom::deform(const Points& p) const {
  Points out(p.rows(), 3);
  for (Eigen::Index i = 0; i < p.rows(); ++i)
    out.row(i) = deform(Vec3(p.row(i).transpose())).transpose();
  return out;
}

geometry::TriangleMesh Phantom::deformed_mesh() const {
  geometry::TriangleMesh m = model;
  m.vertices = deform(model.vertices);
  geometry::compute_normals(m);
  return m;
}

Phantom make_phantom(const PhantomOptions& o) {
  if (!(o.size_x_mm > 0 && o.size_y_mm > 0 && o.cell_mm > 0 && o.line_spacing_mm > 0 &&
        o.sample_spacing_mm > 0 && o.digitized_spacing_mm > 0)) {
    throw std::invalid_argument("make_phantom: sizes and spacings must be > 0");
  }
  if (o.laser_noise_mm < 0 || o.digitizer_noise_mm < 0 || o.exploration_noise_mm < 0 ||
      o.normal_noise_deg < 0 || o.outlier_fraction < 0 || o.outlier_fraction > 1 ||
      o.laser_points < 1) {
    throw std::invalid_argument(
        "make_phantom: noise levels must be >= 0, outlier_fraction in [0, 1]");
  }
  if (o.explore_x_mm > o.size_x_mm || o.explore_y_mm > o.size_y_mm) {
    throw std::invalid_argument("make_phantom: the explored region is larger than the phantom");
  }
  Phantom ph;
  ph.options = o;
  std::mt19937_64 rng(o.seed);

  ph.model = geometry::make_height_field(
      organ_height, {.size_x = o.size_x_mm,
                     .size_y = o.size_y_mm,
                     .cells_x = static_cast<int>(std::round(o.size_x_mm / o.cell_mm)),
                     .cells_y = static_cast<int>(std::round(o.size_y_mm / o.cell_mm))});

  // The planned curve: an S across the dome, dense in x.
  const double half_x = 0.4 * o.size_x_mm, amp = 0.17 * o.size_y_mm;
  auto curve_at = [&](double t) {
    const double x = -half_x + 2.0 * half_x * t,
                 y = amp * std::sin(1.5 * std::numbers::pi * t) - 0.05 * o.size_y_mm;
    return Vec3(x, y, organ_height(x, y));
  };
  const int dense = static_cast<int>(std::ceil(2.0 * half_x / 0.1));
  ph.curve_model.resize(dense + 1, 3);
  for (int i = 0; i <= dense; ++i)
    ph.curve_model.row(i) = curve_at(static_cast<double>(i) / dense).transpose();
  ph.curve_deformed = ph.deform(ph.curve_model);

  // Digitizer frame: a few degrees and centimetres away from the model's.
  ph.laser_from_model.R = geometry::rotation_about({1.0, 0.4, -0.3}, 0.09);
  ph.laser_from_model.t = Vec3(20.0, 10.0, -5.0);
  PointSet laser = geometry::sample_surface(
      ph.model,
      {.count = o.laser_points, .seed = o.seed + 1, .method = geometry::SamplingMethod::random});
  ph.laser_scan.points =
      gaussian_noise(ph.laser_from_model.apply(laser.points), o.laser_noise_mm, rng);
  ph.laser_scan.normals = ph.laser_from_model.apply_to_normals(laser.normals);
  const int digitized =
      std::max(2, static_cast<int>(std::round(2.0 * half_x / o.digitized_spacing_mm)));
  Points dig(digitized + 1, 3);
  for (int i = 0; i <= digitized; ++i)
    dig.row(i) = curve_at(static_cast<double>(i) / digitized).transpose();
  ph.curve_digitized = gaussian_noise(ph.laser_from_model.apply(dig), o.digitizer_noise_mm, rng);
  {  // C̃_gt as digitized on the moved tissue (section 4.3), on a stream of its own
    std::mt19937_64 truth_rng(o.seed + 300);
    ph.curve_truth_digitized = gaussian_noise(ph.deform(dig), o.digitizer_noise_mm, truth_rng);
  }

  // Exploration: raster lines over the central region, a strip of lines skipped, on the deformed
  // surface; the contact normal is the deformed surface's normal, tilted by the estimate's error.
  std::vector<Vec3> pts, nrm;
  const int lines = static_cast<int>(std::floor(o.explore_y_mm / o.line_spacing_mm)) + 1;
  const int samples = static_cast<int>(std::floor(o.explore_x_mm / o.sample_spacing_mm)) + 1;
  const int skip_from = lines / 2 + 1;
  std::normal_distribution<double> tilt(0.0, o.normal_noise_deg * std::numbers::pi / 180.0);
  for (int l = 0; l < lines; ++l) {
    if (l >= skip_from && l < skip_from + o.skipped_lines) continue;
    const double y = -0.5 * o.explore_y_mm + l * o.line_spacing_mm;
    for (int s = 0; s < samples; ++s) {
      const double x = -0.5 * o.explore_x_mm + s * o.sample_spacing_mm, h = 1e-4;
      const Vec3 p = ph.deform(Vec3(x, y, organ_height(x, y)));
      const Vec3 tx = ph.deform(Vec3(x + h, y, organ_height(x + h, y))) -
                      ph.deform(Vec3(x - h, y, organ_height(x - h, y)));
      const Vec3 ty = ph.deform(Vec3(x, y + h, organ_height(x, y + h))) -
                      ph.deform(Vec3(x, y - h, organ_height(x, y - h)));
      pts.push_back(p);
      nrm.push_back(detail::tilted(tx.cross(ty).normalized(), tilt, rng));
    }
  }
  ph.exploration_inliers = static_cast<Eigen::Index>(pts.size());
  ph.exploration =
      detail::with_noise_and_outliers(pts, nrm, o.exploration_noise_mm, o.outlier_fraction, rng);
  return ph;
}

PointSet deformed_laser_scan(const Phantom& ph, Eigen::Index count, double noise_mm,
                             std::uint64_t seed) {
  if (count < 1 || !(noise_mm >= 0.0))
    throw std::invalid_argument("deformed_laser_scan: count >= 1, noise >= 0");
  const PointSet undeformed = geometry::sample_surface(
      ph.model, {.count = count, .seed = seed, .method = geometry::SamplingMethod::random});
  std::mt19937_64 rng(seed + 1);
  return {gaussian_noise(ph.deform(undeformed.points), noise_mm, rng), {}};
}

PointSet Phantom::exploration_share(double share) const {
  const Eigen::Index in = exploration_inliers, out = exploration.size() - in;
  const auto a = static_cast<Eigen::Index>(share * static_cast<double>(in));
  const auto b = static_cast<Eigen::Index>(share * static_cast<double>(out));
  PointSet s;
  s.points.resize(a + b, 3);
  s.points << exploration.points.topRows(a), exploration.points.middleRows(in, b);
  if (exploration.has_normals()) {
    s.normals.resize(a + b, 3);
    s.normals << exploration.normals.topRows(a), exploration.normals.middleRows(in, b);
  }
  return s;
}

}  // namespace vfreg::phantom
