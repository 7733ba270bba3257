#pragma once
// Bernstein polynomial (Bézier) curves and their least-squares fit to ordered points: the smooth VF
// curve C_a of section 4.1 and the ground-truth curve of section 5 (degree 10 in the paper).

#include <Eigen/Core>
#include <vector>

#include "vfreg/geometry/types.hpp"

namespace vfreg::geometry {

class BernsteinCurve {
 public:
  static constexpr int kMaxDegree = 30;

  // control: (degree + 1) × 3. Throws std::invalid_argument for degree outside 1..kMaxDegree.
  explicit BernsteinCurve(Points control);

  int degree() const { return static_cast<int>(control_.rows()) - 1; }
  const Points& control_points() const { return control_; }

  // c(t) for t in [0, 1], by de Casteljau (no allocation).
  Vec3 evaluate(double t) const;
  // d^order c / dt^order, order 0..2 (no allocation).
  Vec3 derivative(double t, int order = 1) const;
  // c(t) for each t.
  Points evaluate(const Eigen::VectorXd& t) const;

  // Arc length from t0 to t1 (Gauss–Legendre, exact to ~1e-13 relative for smooth curves).
  double arc_length(double t0 = 0.0, double t1 = 1.0) const;

  // Parameter of the point closest to p, starting Newton from `t_guess` (clamped to [0, 1]).
  double foot_point(const Vec3& p, double t_guess) const;

 private:
  Points control_;
  Points hodograph1_;  // control points of c'
  Points hodograph2_;  // control points of c''
};

// Points at constant arc-length spacing along the curve from t = 0 to t = 1, ends kept; the spacing
// used is length/round(length/spacing).
Points resample_arc_length(const BernsteinCurve& curve, double spacing);

struct BernsteinFitOptions {
  int degree = 10;           // polynomial degree (the paper uses 10)
  int max_iterations = 500;  // joint refinement rounds (control points and parameters together)
  double tolerance = 1e-12;  // stop when the squared residual falls by less than this, relative
  double max_length_gain = 0.005;    // refuse refinement steps that lengthen the curve beyond this
                                     // fraction of the chord-length fit: on noisy data they fold it
  double min_speed_ratio = 0.3;      // and steps whose least |c'(t)| falls under this share of the
                                     // chord-length fit's: bunched parameters make kinks
  double max_curvature_ratio = 2.0;  // and steps whose largest curvature exceeds the chord-length
                                     // fit's by more than this factor (a VF curve has no kinks)
};

struct BernsteinFit {
  BernsteinCurve curve;
  Eigen::VectorXd parameters;  // foot-point parameter of each sample
  double rms = 0.0;            // RMS distance from the samples to the curve (ε_gt of section 4.2)
  int iterations = 0;          // refinement rounds done
};

// Orthogonal least-squares fit to ordered samples: chord-length parameters and their linear
// least-squares control points, then a joint Gauss–Newton (Levenberg–Marquardt) refinement of the
// control points and each sample's foot-point parameter (ends stay at 0 and 1).
// Throws std::invalid_argument for fewer than degree + 1 samples, NaN/Inf, or zero length.
BernsteinFit fit_bernstein(const Points& samples, const BernsteinFitOptions& options = {});

}  // namespace vfreg::geometry
