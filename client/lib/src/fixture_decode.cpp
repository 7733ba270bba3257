#include "fixture_decode.hpp"

#include "vfreg/wire/convert.hpp"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::client {

FixtureData decode_fixture_data(const ::vfreg::v1::FixtureVersion& m) {
  FixtureData f;
  f.name = m.name();
  f.version = m.version();
  f.mesh = wire::from_proto(m.mesh(), "version.mesh");
  f.curve = wire::from_proto(m.curve(), "version.curve");
  f.curve_confidence_mm = wire::errors_from_proto(m.curve_confidence_mm(), f.curve.rows(),
                                                  "version.curve_confidence_mm");
  // A verdict this build does not know is a WireError: the version is undecodable, not firm.
  f.fit_check = wire::from_proto(m.fit_check(), "version.fit_check");
  f.provisional = m.provisional();
  return f;
}

}  // namespace vfreg::client
