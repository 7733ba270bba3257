#pragma once
// The registration engine's error: bad input found at the API boundary, or a numerical failure.

#include <stdexcept>
#include <string>

namespace vfreg::registration {

class RegistrationError : public std::invalid_argument {
 public:
  enum class Kind {
    invalid_input,  // empty sets, NaN/Inf, bad options, degenerate geometry
    numerical,      // a singular system, σ² collapsing to NaN
  };
  RegistrationError(Kind kind, const std::string& what)
      : std::invalid_argument(what), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

}  // namespace vfreg::registration
