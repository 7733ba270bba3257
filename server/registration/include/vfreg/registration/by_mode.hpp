#pragma once
// One entry point for "register these two sets the way the user chose" — rigid, affine, or DReg —
// from one plain options struct, as the command line and the server take it.

#include <string>

#include "vfreg/api/registration_options.hpp"
#include "vfreg/registration/deformable.hpp"
#include "vfreg/registration/fit_check.hpp"

namespace vfreg::registration {

using api::Mode;
using api::parse_mode;
using api::to_string;

// The rigid mode's M-steps at its last level (RigidOptions::moving_normals).
enum class RigidEnding {
  point_to_point,  // as published (Myronenko & Song 2010, section 4)
  point_to_plane,  // to the model's tangent planes: Y's normals, estimated where it has none
};

// The wire's options (vfreg::api) and what stays in process.
struct ModeOptions : api::RegistrationOptions {
  Backend backend = Backend::tbb;
  // Pose hypotheses before the rigid stage (rigid and nonrigid modes; DeformableOptions'
  // default).
  GlobalStartOptions global_start = DeformableOptions{}.global_start;
  // The rigid mode's ending, with or without a global start. Point to point until the two are
  // measured against each other (perf/global_start).
  RigidEnding rigid_ending = RigidEnding::point_to_point;
  // The result's fit check (fit_check.hpp), the model's shift standing for the curve's: every
  // mode (sets under 10 points are suspect). No pose prior: a registration between arbitrary
  // frames may move the model anywhere (the fixture update's prior is the tissue's motion).
  FitCheckOptions fit_check = [] {
    FitCheckOptions o;
    o.hypotheses.max_offset_mm = o.hypotheses.max_turn_deg = 0.0;
    return o;
  }();
};

// Throws RegistrationError(invalid_input) naming the first option out of range, before any work.
void check(const ModeOptions& options);

// The result carries its fit check (unchecked for a cancelled run).
RegistrationResult register_by_mode(const PointSet& X, const PointSet& Y,
                                    const ModeOptions& options);

}  // namespace vfreg::registration
