#pragma once
// Coherent Point Drift: DReg(X, Y) returns T with T(Y) ≈ X (section 4 of the paper; Myronenko &
// Song, TPAMI 2010, Figs. 2–4). X (N×3) is the fixed data, Y (M×3) the moving model.
//
// Every function validates its input first and throws RegistrationError (a std::invalid_argument)
// naming what is wrong: an empty set, NaN/Inf (with the row), w outside [0, 1), β or λ ≤ 0, a rank
// larger than M, coincident points. Cancellation through the progress callback is not an error:
// the result says Termination::cancelled.

#include "vfreg/registration/options.hpp"
#include "vfreg/registration/result.hpp"

namespace vfreg::registration {

RegistrationResult register_rigid(const Points& X, const Points& Y,
                                  const RigidOptions& options = {});
RegistrationResult register_affine(const Points& X, const Points& Y,
                                   const AffineOptions& options = {});
RegistrationResult register_nonrigid(const Points& X, const Points& Y,
                                     const NonrigidOptions& options = {});

}  // namespace vfreg::registration
