#include "progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace vfreg::cli {

ProgressBar::ProgressBar(std::string label, int max_iterations, bool quiet)
    : label_(std::move(label)),
      max_(std::max(1, max_iterations)),
      active_(!quiet && ::isatty(STDERR_FILENO)) {}

ProgressBar::~ProgressBar() {
  if (drawn_) std::fputs("\n", stderr);
}

registration::ProgressCallback ProgressBar::callback() {
  if (!active_) return {};
  return [this](const registration::IterationInfo& i) {
    constexpr int kWidth = 24;
    const int filled = std::clamp(i.iteration * kWidth / max_, 0, kWidth);
    std::fprintf(stderr, "\r%s [%.*s%*s] it %4d  sigma %.3g mm  change %.2g   ", label_.c_str(),
                 filled, "########################", kWidth - filled, "", i.iteration,
                 std::sqrt(i.sigma2), i.change);
    std::fflush(stderr);
    drawn_ = true;
    return true;
  };
}

}  // namespace vfreg::cli
