#pragma once
// Between the wire messages of proto/vfreg/v1 and the plain types that travel on them (vfreg::api,
// and geometry's correspondences), for the server and the client alike. Reading a message checks
// it completely and throws WireError naming the field at fault. The engine's own types (its
// Transform, a stored FixtureVersion) are converted on the server's side of the wire
// (vfreg/service/engine_wire.hpp), so that nothing here knows the engine.

#include <string>

#include "vfreg/api/fit_check.hpp"
#include "vfreg/api/model_info.hpp"
#include "vfreg/api/progress.hpp"
#include "vfreg/api/registration_stats.hpp"
#include "vfreg/geometry/correspondences.hpp"
#include "vfreg/v1/fixtures.pb.h"
#include "vfreg/v1/registration.pb.h"
#include "vfreg/wire/geometry.hpp"

namespace vfreg::wire {

namespace v1 = ::vfreg::v1;

// Registration progress and results.
void to_proto(const api::IterationInfo& i, v1::Progress* m);
api::IterationInfo from_proto(const v1::Progress& m);
void to_proto(const api::RegistrationStats& s, v1::RegistrationStats* m);
api::RegistrationStats from_proto(const v1::RegistrationStats& m);
void to_proto(const geometry::Correspondences& c, v1::Correspondences* m);
geometry::Correspondences from_proto(const v1::Correspondences& m, const std::string& field);
// An unset message reads as unchecked; a verdict this build does not know throws WireError (a
// robot must not take an answer it cannot judge for a firm one).
void to_proto(const api::FitCheck& f, v1::FitCheck* m);
api::FitCheck from_proto(const v1::FitCheck& m, const std::string& field);

// Models.
void to_proto(const api::ModelInfo& i, v1::ModelInfo* m);
api::ModelInfo from_proto(const v1::ModelInfo& m);

}  // namespace vfreg::wire
