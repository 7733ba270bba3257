#pragma once
// The error every reader and writer throws: which file, where in it, and what was expected.

#include <stdexcept>
#include <string>

namespace vfreg::geometry {

class FormatError : public std::runtime_error {
 public:
  // location: "line 12", "byte 84", or empty when the whole file is at fault.
  FormatError(std::string file, std::string location, const std::string& what);

  const std::string& file() const { return file_; }
  const std::string& location() const { return location_; }

 private:
  std::string file_;
  std::string location_;
};

}  // namespace vfreg::geometry
