#pragma once
// A fixture version the wire cannot decode (a bad index, a confidence of the wrong length, a fit
// verdict this build does not know), as FixtureLink::get_fixture throws it: which version, so
// that the caller can turn that one down and look at another, and the field at fault (what()).

#include <string>

#include "vfreg/wire/geometry.hpp"

namespace vfreg::client {

class UndecodableVersion : public wire::WireError {
 public:
  UndecodableVersion(int version, const std::string& why)
      : wire::WireError(why), version_(version) {}
  int version() const { return version_; }

 private:
  int version_;
};

}  // namespace vfreg::client
