#pragma once
// The model store in a PostgreSQL database, shared by every vfreg-server replica that is given
// its URI. Models and fixture versions are rows written in transactions (a lost connection or a
// killed server leaves nothing half-written); version numbers are allocated by the database under
// the model row's lock and a unique (model, version), so updates through different replicas get
// distinct consecutive numbers. Each commit NOTIFYs `vfreg_changes`, and every replica LISTENs:
// on_change runs for versions made anywhere. The schema is migrated at start (pg/schema.hpp).
//
// While the database is away, calls throw StoreError(unavailable) at once and the store
// reconnects with backoff; nothing needs restarting.

#include <memory>

#include "vfreg/fixture/model_store.hpp"

namespace vfreg::service {

class PostgresStore final : public fixture::ModelStore {
 public:
  // `uri`: libpq's postgresql://USER:PASSWORD@HOST:PORT/DB?… (or host=/a/socket/dir). Connects and
  // migrates: StoreError(unavailable) if the database cannot be reached, StoreError(io) if its
  // schema is newer than this server knows or cannot be made.
  explicit PostgresStore(const std::string& uri);
  ~PostgresStore() override;

  void create(const std::string& name, const fixture::AprioriModel& model) override;
  fixture::AprioriModel model(const std::string& name) const override;
  fixture::ModelInfo info(const std::string& name) const override;
  std::vector<fixture::ModelInfo> list(std::vector<std::string>* set_aside = nullptr) const override;
  void remove(const std::string& name) override;
  int add_version(const std::string& name, fixture::FixtureVersion version) override;
  fixture::FixtureVersion version(const std::string& name, int version = 0) const override;
  int latest_version(const std::string& name) const override;
  std::string describe() const override;
  void on_change(std::function<void()> on_change) override;

  // Whether it is listening for other replicas' changes now (false while the database is away).
  bool listening() const;
  // The schema version the database had before this store migrated it (0: it was new).
  int schema_found() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Whether `store` names a PostgreSQL database (postgresql:// or postgres://).
bool is_postgres_uri(const std::string& store);

}  // namespace vfreg::service
