#pragma once
// A fixture version message as the robot renders it (mesh, curve, per-sample error, fit check,
// provisional or final), checked; the full client decodes the rest on top. WireError names the
// field at fault.

#include "vfreg/client/fixture_data.hpp"
#include "vfreg/v1/fixtures.pb.h"

namespace vfreg::client {

FixtureData decode_fixture_data(const ::vfreg::v1::FixtureVersion& m);

}  // namespace vfreg::client
