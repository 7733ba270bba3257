#pragma once
// One entry point for "register these two sets the way the user chose" — rigid, affine, or DReg —
// from one plain options struct, as the command line and the server take it.

#include <string>

#include "vfreg/registration/deformable.hpp"

namespace vfreg::registration {

enum class Mode { rigid, affine, nonrigid };  // nonrigid: DReg (rigid stage, then nonrigid)

struct ModeOptions {
  Mode mode = Mode::nonrigid;
  double w = 0.1;
  int max_iterations = 150;  // per stage
  double tolerance = 1e-6;
  double beta_mm = 20.0;  // DReg's default
  double lambda = 10.0;
  NonrigidSolver solver = NonrigidSolver::automatic;
  int rank = 0;
  Backend backend = Backend::tbb;
  ProgressCallback progress;
};

// Throws RegistrationError(invalid_input) naming the first option out of range, before any work.
void check(const ModeOptions& options);

RegistrationResult register_by_mode(const PointSet& X, const PointSet& Y,
                                    const ModeOptions& options);

// "rigid", "affine", "nonrigid"; parse_mode throws std::invalid_argument otherwise.
const char* to_string(Mode mode);
Mode parse_mode(const std::string& name);

}  // namespace vfreg::registration
