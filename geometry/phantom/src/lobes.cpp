#include "lobes.hpp"

#include <cmath>
#include <numbers>

namespace vfreg::phantom::detail {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Vector2d direction(double deg) { return {std::cos(deg * kDeg), std::sin(deg * kDeg)}; }

// The height's gradient, by central differences (the lobes are smooth on a 1e-4 mm scale).
Eigen::Vector2d gradient(const LobesSpec& s, double x, double y) {
  const double h = 1e-4;
  return {(lobes_height(s, x + h, y) - lobes_height(s, x - h, y)) / (2 * h),
          (lobes_height(s, x, y + h) - lobes_height(s, x, y - h)) / (2 * h)};
}

}  // namespace

double lobes_height(const LobesSpec& s, double x, double y) {
  double z = 0.0;
  for (const Lobe& l : s.lobes) {
    const Eigen::Vector2d a = direction(l.angle_deg), d(x - l.x, y - l.y);
    const double along = d.dot(a), across = a.x() * d.y() - a.y() * d.x();
    z += l.height_mm * std::exp(-0.5 * (along * along / (l.sx_mm * l.sx_mm) +
                                        across * across / (l.sy_mm * l.sy_mm)));
  }
  const double v = Eigen::Vector2d(x, y).dot(direction(s.curl_axis_deg));
  return z - 0.5 * s.curl_per_mm * v * v;
}

Vec3 lobes_deform(const LobesSpec& s, const Vec3& p) {
  Vec3 q = p;
  for (const Press& k : s.presses) {  // along the surface's inward normal, dragged sideways
    const double r = std::hypot(p.x() - k.x, p.y() - k.y) / k.radius_mm;
    if (r >= 1.0) continue;
    const double phi = std::pow(1.0 - r, 4) * (1.0 + 4.0 * r);
    const Eigen::Vector2d g = gradient(s, p.x(), p.y());
    const Vec3 outward = Vec3(-g.x(), -g.y(), 1.0).normalized();
    q += phi * (-k.depth_mm * outward + Vec3(k.drag_x_mm, k.drag_y_mm, 0.0));
  }
  if (s.stretch != 0.0) {
    const Eigen::Vector2d b = direction(s.stretch_axis_deg);
    q.head<2>() += s.stretch * b.dot(p.head<2>()) * b;
  }
  if (s.fold_deg != 0.0) {  // the (u, z) plane turns about the hinge line
    const Eigen::Vector2d a = direction(s.fold_axis_deg);
    const double z0 = lobes_height(s, s.fold_offset_mm * a.x(), s.fold_offset_mm * a.y());
    const double u = a.dot(q.head<2>()) - s.fold_offset_mm, z = q.z() - z0;
    const double t = s.fold_deg * kDeg * 0.5 * (1.0 + std::tanh(u / s.fold_width_mm));
    const double u2 = u * std::cos(t) + z * std::sin(t), z2 = -u * std::sin(t) + z * std::cos(t);
    q.head<2>() += (u2 - u) * a;
    q.z() = z0 + z2;
  }
  return q;
}

LobesSpec draw_lobes(double size_x_mm, double size_y_mm, bool deformed, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in = [&](double a, double b) { return a + (b - a) * u(rng); };
  const double hx = size_x_mm / 2, hy = size_y_mm / 2;
  LobesSpec s;
  // One main lobe near the middle, one to three more anywhere, some of them hollows.
  s.lobes.push_back({in(-0.2, 0.2) * hx, in(-0.2, 0.2) * hy, in(0.2, 0.35) * size_x_mm,
                     in(0.2, 0.35) * size_y_mm, in(0, 180), in(6, 14)});
  const int more = 1 + static_cast<int>(u(rng) * 3);
  for (int k = 0; k < more; ++k) {
    const double h = in(2, 7) * (u(rng) < 0.35 ? -1.0 : 1.0);
    s.lobes.push_back({in(-0.7, 0.7) * hx, in(-0.7, 0.7) * hy, std::max(8.0, in(0.12, 0.3) * size_x_mm),
                       std::max(8.0, in(0.12, 0.3) * size_y_mm), in(0, 180), h});
  }
  s.curl_per_mm = in(1.0 / 200, 1.0 / 60) * (u(rng) < 0.5 ? -1.0 : 1.0);
  s.curl_axis_deg = in(0, 180);
  if (!deformed) return s;
  if (u(rng) < 0.8) {
    s.fold_deg = in(2, 12), s.fold_axis_deg = in(0, 360);
    s.fold_offset_mm = in(-0.25, 0.25) * hx, s.fold_width_mm = in(4, 12);
  }
  const int presses = static_cast<int>(u(rng) * 4);
  for (int k = 0; k < presses; ++k)
    s.presses.push_back({in(-0.7, 0.7) * hx, in(-0.7, 0.7) * hy, in(12, 35), in(1, 4), in(-1, 1),
                         in(-1, 1)});
  if (u(rng) < 0.5) s.stretch = in(0.0, 0.015), s.stretch_axis_deg = in(0, 180);
  return s;
}

}  // namespace vfreg::phantom::detail
