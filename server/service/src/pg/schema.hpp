#pragma once
// The database schema, as numbered migrations applied in order at start. `schema_version` holds
// the migrations applied; a database newer than this server knows is refused.

#include "connection.hpp"

namespace vfreg::service::pg {

// The schema version this server writes and reads.
int known_schema_version();

// Applies the missing migrations; run it in a transaction (Pool::run), whose advisory lock keeps
// replicas starting together from racing. Returns the version found before (0: a new database).
// Throws Error, or StoreError(io) if the database is newer than known_schema_version().
int migrate(Connection& c);

}  // namespace vfreg::service::pg
