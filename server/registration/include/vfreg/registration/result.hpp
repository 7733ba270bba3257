#pragma once
// What every registration returns.

#include <string>

#include "vfreg/api/fit_check.hpp"
#include "vfreg/api/registration_stats.hpp"
#include "vfreg/registration/estep.hpp"
#include "vfreg/registration/transform.hpp"

namespace vfreg::registration {

// The wire's types (vfreg::api): one definition for the engine, the service and the client.
using api::RegistrationStats;
using api::Termination;
using api::to_string;

struct RegistrationResult {
  Transform transform;              // applies to any points, caller's units
  Points moved;                     // T(Y)
  Correspondences correspondences;  // L_corr: for each y_m the x_n of largest posterior
  RegistrationStats stats;
  api::FitCheck fit_check;  // unchecked unless the caller ran one (fit_check.hpp)
};

}  // namespace vfreg::registration
