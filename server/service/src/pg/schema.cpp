#include "schema.hpp"

#include <string>

#include "vfreg/fixture/model_store.hpp"

namespace vfreg::service::pg {
namespace {

// Migration k (1-based) takes the schema from version k-1 to k. Append only; never edit one that
// has shipped.
const char* const kMigrations[] = {
    // 1: models and their fixture versions. A model's `versions` counts the versions made: its
    // row lock allocates the next number, and (model, version) is unique besides.
    R"sql(
CREATE TABLE models (
  name     text PRIMARY KEY,
  versions integer NOT NULL DEFAULT 0 CHECK (versions >= 0),
  record   jsonb NOT NULL,
  geometry bytea NOT NULL,
  created  timestamptz NOT NULL DEFAULT now()
);
CREATE TABLE fixture_versions (
  model    text NOT NULL REFERENCES models (name) ON DELETE CASCADE,
  version  integer NOT NULL CHECK (version > 0),
  record   jsonb NOT NULL,
  geometry bytea NOT NULL,
  created  timestamptz NOT NULL DEFAULT now(),
  CONSTRAINT fixture_versions_model_version UNIQUE (model, version)
);
)sql",
};

constexpr long long kMigrationLock = 0x76667265670001;  // "vfreg" + 1: the advisory lock's key

}  // namespace

int known_schema_version() {
  return static_cast<int>(std::size(kMigrations));
}

int migrate(Connection& c) {
  c.exec("SELECT pg_advisory_xact_lock($1)", {{std::to_string(kMigrationLock)}});
  c.exec("CREATE TABLE IF NOT EXISTS schema_version (version integer NOT NULL, "
         "applied timestamptz NOT NULL DEFAULT now())");
  const Result r = c.exec("SELECT coalesce(max(version), 0)::text FROM schema_version");
  const int found = std::stoi(std::string(r.at(0, 0)));
  if (found > known_schema_version())
    throw fixture::StoreError(fixture::StoreError::Kind::io,
                              "the database's schema is version " + std::to_string(found) +
                                  ", newer than this vfreg-server knows (" +
                                  std::to_string(known_schema_version()) +
                                  "): upgrade the server, or give it another database");
  for (int v = found + 1; v <= known_schema_version(); ++v) {
    c.script(kMigrations[v - 1]);
    c.exec("INSERT INTO schema_version (version) VALUES ($1)", {{std::to_string(v)}});
  }
  return found;
}

}  // namespace vfreg::service::pg
