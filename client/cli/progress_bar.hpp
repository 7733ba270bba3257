#pragma once
// The progress line a terminal sees during a registration; nothing when stderr is not a TTY.

#include <string>

#include "vfreg/registration/options.hpp"

namespace vfreg::cli {

class ProgressBar {
 public:
  // Shown only when stderr is a terminal and not `quiet`.
  ProgressBar(std::string label, int max_iterations, bool quiet);
  ~ProgressBar();
  // A callback for the engine: redraws `label [#####    ] it 12  σ 0.43 mm  Δ 3.1e-05`.
  registration::ProgressCallback callback();

 private:
  std::string label_;
  int max_;
  bool active_;
  bool drawn_ = false;
};

}  // namespace vfreg::cli
