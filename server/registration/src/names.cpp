#include <stdexcept>

#include "vfreg/registration/options.hpp"
#include "vfreg/registration/result.hpp"

namespace vfreg::registration {

const char* to_string(NonrigidSolver solver) {
  switch (solver) {
    case NonrigidSolver::automatic:
      return "automatic";
    case NonrigidSolver::dense:
      return "dense";
    case NonrigidSolver::lowrank:
      return "lowrank";
    case NonrigidSolver::sparse:
      return "sparse";
  }
  return "?";
}

NonrigidSolver parse_solver(const std::string& name) {
  if (name == "auto" || name == "automatic") return NonrigidSolver::automatic;
  if (name == "dense") return NonrigidSolver::dense;
  if (name == "lowrank") return NonrigidSolver::lowrank;
  if (name == "sparse") return NonrigidSolver::sparse;
  throw std::invalid_argument("unknown solver '" + name + "' (auto, dense, lowrank or sparse)");
}

const char* to_string(Termination t) {
  switch (t) {
    case Termination::converged:
      return "converged";
    case Termination::max_iterations:
      return "max_iterations";
    case Termination::cancelled:
      return "cancelled";
  }
  return "?";
}

}  // namespace vfreg::registration
