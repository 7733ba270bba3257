#include "requests.hpp"

#include <cmath>
#include <sstream>

#include "vfreg/fixture/model_store.hpp"
#include "vfreg/geometry/polyline.hpp"

namespace vfreg::service {
namespace {

using wire::WireError;

// A number as a person reads it: 6 significant digits.
std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

[[noreturn]] void refuse(const std::string& field, const std::string& rule) {
  throw WireError(field + ": " + rule);
}

// Upper bounds, generous but physical (docs/api.md, Options): a length beyond a metre is no
// tissue's, a rigidity beyond 1e6 no longer bends, a relative tolerance beyond 1 stops at once.
constexpr double kMaxLengthMm = 1000.0;
constexpr double kMaxLambda = 1e6;
constexpr double kMaxTolerance = 1.0;
// The fewest points a registration is determined by: an affine map needs 4 off one plane (rigid
// 3); the fixture's scans and laser scans 10 (its global start's minimum).
constexpr Eigen::Index kMinRegisterPoints = 4;
constexpr Eigen::Index kMinScanPoints = 10;

// A field whose 0 means the engine's default `fallback`: otherwise finite and in (0, hi].
double positive_or_default(double value, const std::string& field, double fallback, double hi) {
  if (value == 0.0) return fallback;
  if (!std::isfinite(value) || !(value > 0.0) || value > hi)
    refuse(field, "must be finite and in (0, " + num(hi) + "] (0: " + num(fallback) + ")");
  return value;
}

void require_points(const geometry::PointSet& set, const std::string& field, Eigen::Index min) {
  if (set.size() == 0) refuse(field, "no points");
  if (set.size() < min)
    refuse(field, std::to_string(set.size()) + " points (at least " + std::to_string(min) + ")");
}

// An integer field whose 0 means `fallback`: otherwise in [lo, hi].
int in_range_or_default(int value, const std::string& field, int lo, int hi, int fallback) {
  if (value == 0) return fallback;
  if (value < lo || value > hi)
    refuse(field, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                      "] (0: " + std::to_string(fallback) + ")");
  return value;
}

registration::Mode mode_of(v1::Mode m) {
  switch (m) {
    case v1::MODE_NONRIGID:
      return registration::Mode::nonrigid;
    case v1::MODE_RIGID:
      return registration::Mode::rigid;
    case v1::MODE_AFFINE:
      return registration::Mode::affine;
    default:
      refuse("mode", "unknown value " + std::to_string(m));
  }
}

registration::NonrigidSolver solver_of(v1::Solver s) {
  switch (s) {
    case v1::SOLVER_AUTO:
      return registration::NonrigidSolver::automatic;
    case v1::SOLVER_DENSE:
      return registration::NonrigidSolver::dense;
    case v1::SOLVER_LOWRANK:
      return registration::NonrigidSolver::lowrank;
    case v1::SOLVER_SPARSE:
      return registration::NonrigidSolver::sparse;
    default:
      refuse("options.solver", "unknown value " + std::to_string(s));
  }
}

fixture::LaserRegistration laser_mode_of(v1::LaserMode m) {
  switch (m) {
    case v1::LASER_NONRIGID:
      return fixture::LaserRegistration::nonrigid;
    case v1::LASER_RIGID:
      return fixture::LaserRegistration::rigid;
    case v1::LASER_AFFINE:
      return fixture::LaserRegistration::affine;
    default:
      refuse("options.laser_mode", "unknown value " + std::to_string(m));
  }
}

// ModelOptions, with what the spacings make of this mesh and curve bounded like any point set.
fixture::ModelOptions model_options(const v1::ModelOptions& p, const CreateModelInput& in,
                                    const wire::Limits& limits) {
  fixture::ModelOptions o;
  o.degree = in_range_or_default(p.degree(), "options.degree", 1,
                                 geometry::BernsteinCurve::kMaxDegree, o.degree);
  o.curve_spacing_mm = positive_or_default(p.curve_spacing_mm(), "options.curve_spacing_mm",
                                           o.curve_spacing_mm, kMaxLengthMm);
  o.sample_spacing_mm = positive_or_default(p.sample_spacing_mm(), "options.sample_spacing_mm",
                                            o.sample_spacing_mm, kMaxLengthMm);
  o.laser = laser_mode_of(p.laser_mode());
  o.max_curve_distance_mm =
      positive_or_default(p.max_curve_distance_mm(), "options.max_curve_distance_mm",
                          o.max_curve_distance_mm, kMaxLengthMm);
  const auto max = static_cast<double>(limits.max_points);
  // P_a's size from the spacing, as geometry::sample_surface counts it (a hexagonal packing).
  const double area = geometry::surface_area(in.mesh);
  const double points =
      std::round(area / (0.5 * std::sqrt(3.0) * o.sample_spacing_mm * o.sample_spacing_mm));
  if (!(points >= 1.0) || points > max)
    refuse("options.sample_spacing_mm", num(o.sample_spacing_mm) + " mm gives " + num(points) +
                                            " points on this mesh's " + num(area) + " mm² (1 to " +
                                            std::to_string(limits.max_points) + ")");
  // C_a's length is about C_dig's (T1 moves it little).
  const double length = geometry::arc_length(in.curve), samples = length / o.curve_spacing_mm + 1;
  if (samples > max)
    refuse("options.curve_spacing_mm",
           num(o.curve_spacing_mm) + " mm gives " + num(samples) + " samples on this " +
               num(length) + " mm curve (at most " + std::to_string(limits.max_points) + ")");
  if (in.curve.rows() <= o.degree)
    refuse("curve_digitized", std::to_string(in.curve.rows()) + " points cannot fit a degree " +
                                  std::to_string(o.degree) + " curve (at least " +
                                  std::to_string(o.degree + 1) + ")");
  return o;
}

}  // namespace

void require_name(const std::string& name) {
  if (!fixture::valid_model_name(name))
    throw WireError("name: '" + name.substr(0, 80) +
                    "' is not a model name (1-64 of letters, digits, '_', '-', '.')");
}

registration::ModeOptions mode_options(const v1::RegisterRequest& r, Eigen::Index moving_points) {
  registration::ModeOptions o;
  o.mode = mode_of(r.mode());
  const auto& p = r.options();
  if (p.has_w()) {
    if (!(p.w() >= 0.0 && p.w() < 1.0)) refuse("options.w", "must be finite and in [0, 1)");
    o.w = p.w();
  }
  o.max_iterations = in_range_or_default(p.max_iterations(), "options.max_iterations", 1, 100000,
                                         o.max_iterations);
  if (p.has_tolerance()) {
    if (!(p.tolerance() >= 0.0 && p.tolerance() <= kMaxTolerance))
      refuse("options.tolerance", "must be finite and in [0, " + num(kMaxTolerance) + "]");
    o.tolerance = p.tolerance();
  }
  o.beta_mm = positive_or_default(p.beta_mm(), "options.beta_mm", o.beta_mm, kMaxLengthMm);
  o.lambda = positive_or_default(p.lambda(), "options.lambda", o.lambda, kMaxLambda);
  o.solver = solver_of(p.solver());
  if (p.rank() < 0 || p.rank() > moving_points)
    refuse("options.rank", std::to_string(p.rank()) + " is not in [0, " +
                               std::to_string(moving_points) +
                               "] (0: chosen by the engine; at most the moving points)");
  o.rank = p.rank();
  return o;
}

RegisterInput read_request(const v1::RegisterRequest& r, const wire::Limits& limits) {
  RegisterInput in;
  in.fixed = wire::from_proto(r.fixed(), "fixed", limits);
  in.moving = wire::from_proto(r.moving(), "moving", limits);
  require_points(in.fixed, "fixed", kMinRegisterPoints);
  require_points(in.moving, "moving", kMinRegisterPoints);
  in.options = mode_options(r, in.moving.size());
  return in;
}

CreateModelInput read_request(const v1::CreateModelRequest& r, const wire::Limits& limits) {
  CreateModelInput in;
  require_name(r.name());
  in.name = r.name();
  in.mesh = wire::from_proto(r.mesh(), "mesh", limits);
  if (in.mesh.face_count() == 0) refuse("mesh", "no faces");
  if (!(geometry::surface_area(in.mesh) > 0.0)) refuse("mesh", "zero area");
  in.curve = wire::from_proto(r.curve_digitized(), "curve_digitized", limits);
  if (in.curve.rows() > 1 && !(geometry::arc_length(in.curve) > 0.0))
    refuse("curve_digitized", "its points all coincide");
  in.laser = wire::from_proto(r.laser_scan(), "laser_scan", limits);
  if (in.laser.size() != 0) require_points(in.laser, "laser_scan", kMinScanPoints);
  in.options = model_options(r.options(), in, limits);
  return in;
}

UpdateFixtureInput read_request(const v1::UpdateFixtureRequest& r, const wire::Limits& limits) {
  UpdateFixtureInput in;
  require_name(r.name());
  in.name = r.name();
  in.scan = wire::from_proto(r.scan(), "scan", limits);
  require_points(in.scan, "scan", kMinScanPoints);  // a provisional batch's too
  in.provisional = r.provisional();
  return in;
}

}  // namespace vfreg::service
