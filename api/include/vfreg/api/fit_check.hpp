#pragma once
// Whether the data single out the answer a registration gives (issue 33): its residual to the
// scan, the share of the scan it explains, and the best distinct pose hypothesis' gap. A wrong
// answer may come out; it must not come out looking like a right one.

#include <cmath>
#include <limits>
#include <string>

namespace vfreg::api {

enum class FitVerdict {
  unchecked,  // no check was made (a version stored before there was one, a cancelled run)
  ok,         // the data single out this answer and it explains them
  suspect,    // another answer explains the data nearly as well, or this one explains them badly
};

// "unchecked", "ok", "suspect" (the wire's and the store's spelling).
inline const char* to_string(FitVerdict v) {
  switch (v) {
    case FitVerdict::unchecked:
      return "unchecked";
    case FitVerdict::ok:
      return "ok";
    case FitVerdict::suspect:
      return "suspect";
  }
  return "?";
}

// to_string's inverse; anything else is unchecked.
inline FitVerdict parse_fit_verdict(const std::string& s) {
  if (s == "ok") return FitVerdict::ok;
  if (s == "suspect") return FitVerdict::suspect;
  return FitVerdict::unchecked;
}

// The best pose hypothesis distinct from the answer (one that moves the curve, or the model
// where there is no curve, by more than the check's distinct distance).
struct RunnerUp {
  // Its score less the answer's (the truncated point-to-surface score of
  // registration::PoseHypothesis, 0 a perfect fit and 1 nothing fitting): how much worse it
  // explains the data; negative where it explains them better. NaN: no distinct hypothesis.
  double score_gap = std::numeric_limits<double>::quiet_NaN();
  double curve_shift_mm = std::numeric_limits<double>::quiet_NaN();  // RMS, how far it moves the curve
  bool exists() const { return std::isfinite(score_gap); }
};

struct FitCheck {
  FitVerdict verdict = FitVerdict::unchecked;
  double residual_mm = std::numeric_limits<double>::quiet_NaN();      // RMS scan-to-surface distance of the inliers
  double inlier_fraction = std::numeric_limits<double>::quiet_NaN();  // scan points the answer's surface explains
  double roughness_mm = std::numeric_limits<double>::quiet_NaN();     // the scan's own, about its local planes
  RunnerUp runner_up;
  std::string reason;  // why suspect, in words; empty for ok
  bool suspect() const { return verdict == FitVerdict::suspect; }
};

}  // namespace vfreg::api
