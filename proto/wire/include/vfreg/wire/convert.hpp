#pragma once
// Between the wire messages of proto/vfreg/v1 and vfreg's own types, for the server and the client
// alike. Reading a message checks it completely (sizes, indices, finiteness, limits) and throws
// WireError naming the field at fault, so nothing malformed reaches the engine.

#include <stdexcept>
#include <string>

#include "vfreg/fixture/model_store.hpp"
#include "vfreg/registration/result.hpp"
#include "vfreg/v1/fixtures.pb.h"
#include "vfreg/v1/registration.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::wire {

namespace v1 = ::vfreg::v1;

registration::Transform from_proto(const v1::Transform& m, const std::string& field);

void to_proto(const registration::Transform& t, v1::Transform* m);

// Registration results.
void to_proto(const registration::IterationInfo& i, v1::Progress* m);
registration::IterationInfo from_proto(const v1::Progress& m);
void to_proto(const registration::RegistrationStats& s, v1::RegistrationStats* m);
registration::RegistrationStats from_proto(const v1::RegistrationStats& m);
void to_proto(const registration::Correspondences& c, v1::Correspondences* m);
registration::Correspondences from_proto(const v1::Correspondences& m, const std::string& field);

// Models and fixture versions.
void to_proto(const fixture::ModelInfo& i, v1::ModelInfo* m);
fixture::ModelInfo from_proto(const v1::ModelInfo& m);
void to_proto(const std::string& name, const fixture::FixtureVersion& v, v1::FixtureVersion* m);
fixture::FixtureVersion from_proto(const v1::FixtureVersion& m, const std::string& field,
                                   const Limits& limits = {});

}  // namespace vfreg::wire
