#include "vfreg/service/postgres_store.hpp"

#include <mutex>

#include "pg/listener.hpp"
#include "pg/pool.hpp"
#include "pg/schema.hpp"
#include "vfreg/fixture/store_records.hpp"
#include "vfreg/wire/convert.hpp"

namespace vfreg::service {
namespace {

using fixture::StoreError;
constexpr const char* kChannel = "vfreg_changes";

// The geometry of a model or version travels as the wire's own messages; the rest is the JSON
// record both stores keep.
std::string geometry_of(const fixture::AprioriModel& m) {
  v1::Model g;
  wire::to_proto(m.mesh, g.mutable_mesh());
  wire::to_proto(m.points, g.mutable_points());
  wire::to_proto(m.curve, g.mutable_curve());
  wire::to_proto(m.curve_digitized, g.mutable_curve_digitized());
  return g.SerializeAsString();
}

std::string geometry_of(const fixture::FixtureVersion& v) {
  v1::FixtureVersion g;
  wire::to_proto(v.mesh, g.mutable_mesh());
  wire::to_proto(v.points, g.mutable_points());
  wire::to_proto(v.curve, g.mutable_curve());
  return g.SerializeAsString();
}

template <class Message, class Read>
void read_geometry(std::string_view bytes, const std::string& where, Read&& read) {
  Message g;
  if (!g.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())))
    throw StoreError(StoreError::Kind::corrupt, where + ": geometry does not parse");
  try {
    read(g);
  } catch (const std::exception& e) {  // WireError: a count or value out of range
    throw StoreError(StoreError::Kind::corrupt, where + ": " + e.what());
  }
}

StoreError database_error(const pg::Error& e) {
  return StoreError(StoreError::Kind::io, std::string("the database: ") + e.what());
}

StoreError no_model(const std::string& name) {
  return StoreError(StoreError::Kind::not_found, "no model '" + name + "'");
}

}  // namespace

bool is_postgres_uri(const std::string& store) {
  return store.rfind("postgresql://", 0) == 0 || store.rfind("postgres://", 0) == 0;
}

struct PostgresStore::Impl {
  explicit Impl(const std::string& uri) : pool(uri) {}

  // Runs `work`, turning a failed statement into StoreError(io) (connection loss is already
  // StoreError(unavailable)).
  template <class Work>
  void run(Work&& work, bool transaction) {
    try {
      pool.run(work, transaction);
    } catch (const pg::Error& e) {
      throw database_error(e);
    }
  }
  void notify(pg::Connection& c, const std::string& name) {
    c.exec("SELECT pg_notify($1, $2)", {{kChannel}, {name}});
  }
  void news() {
    std::lock_guard lock(callback_mutex);
    if (callback) callback();
  }

  pg::Pool pool;
  int schema_found = 0;
  std::mutex callback_mutex;  // held while the callback runs: on_change(nullptr) waits it out
  std::function<void()> callback;
  std::unique_ptr<pg::Listener> listener;  // last: it calls into the rest
};

PostgresStore::PostgresStore(const std::string& uri) : impl_(std::make_unique<Impl>(uri)) {
  impl_->run([&](pg::Connection& c) { impl_->schema_found = pg::migrate(c); }, true);
  impl_->listener = std::make_unique<pg::Listener>(
      uri, kChannel, [this] { impl_->news(); }, [this] { impl_->pool.reset_backoff(); });
}

PostgresStore::~PostgresStore() {
  impl_->listener.reset();
}

bool PostgresStore::listening() const {
  return impl_->listener->connected();
}

int PostgresStore::schema_found() const {
  return impl_->schema_found;
}

std::string PostgresStore::describe() const {
  return "PostgreSQL " + pg::redacted(impl_->pool.uri());
}

void PostgresStore::on_change(std::function<void()> f) {
  std::lock_guard lock(impl_->callback_mutex);
  impl_->callback = std::move(f);
}

void PostgresStore::create(const std::string& name, const fixture::AprioriModel& m) {
  fixture::require_model_name(name);
  const std::string record = fixture::model_record(name, m), geometry = geometry_of(m);
  impl_->run(
      [&](pg::Connection& c) {
        const pg::Result r = c.exec(
            "INSERT INTO models (name, record, geometry) VALUES ($1, $2::jsonb, $3) "
            "ON CONFLICT (name) DO NOTHING",
            {{name}, {record}, {geometry, true}});
        if (r.affected() == 0)
          throw StoreError(StoreError::Kind::exists, "model '" + name + "' exists already");
        impl_->notify(c, name);
      },
      true);
}

fixture::AprioriModel PostgresStore::model(const std::string& name) const {
  fixture::require_model_name(name);
  fixture::AprioriModel m;
  impl_->run(
      [&](pg::Connection& c) {
        const pg::Result r = c.exec("SELECT record::text, geometry FROM models WHERE name = $1",
                                    {{name}}, true);
        if (r.rows() == 0) throw no_model(name);
        const std::string where = "model '" + name + "'";
        read_geometry<v1::Model>(r.at(0, 1), where, [&](const v1::Model& g) {
          m.mesh = wire::from_proto(g.mesh(), "mesh");
          m.points = wire::from_proto(g.points(), "points");
          m.curve = wire::from_proto(g.curve(), "curve");
          m.curve_digitized = wire::from_proto(g.curve_digitized(), "curve_digitized");
        });
        fixture::read_model_record(std::string(r.at(0, 0)), m, where);
      },
      false);
  return m;
}

fixture::ModelInfo PostgresStore::info(const std::string& name) const {
  fixture::require_model_name(name);
  fixture::ModelInfo i;
  impl_->run(
      [&](pg::Connection& c) {
        const pg::Result r =
            c.exec("SELECT versions::text, record::text FROM models WHERE name = $1", {{name}});
        if (r.rows() == 0) throw no_model(name);
        i = fixture::info_of_record(name, std::string(r.at(0, 1)),
                                    std::stoi(std::string(r.at(0, 0))), "model '" + name + "'");
      },
      false);
  return i;
}

std::vector<fixture::ModelInfo> PostgresStore::list(std::vector<std::string>* set_aside) const {
  std::vector<fixture::ModelInfo> out;
  impl_->run(
      [&](pg::Connection& c) {
        out.clear();
        const pg::Result r =
            c.exec("SELECT name, versions::text, record::text FROM models ORDER BY name");
        for (int row = 0; row < r.rows(); ++row) {
          const std::string name(r.at(row, 0));
          try {
            out.push_back(fixture::info_of_record(name, std::string(r.at(row, 2)),
                                                  std::stoi(std::string(r.at(row, 1))),
                                                  "model '" + name + "'"));
          } catch (const StoreError& e) {  // shared: reported, never moved or deleted
            if (set_aside) set_aside->push_back(std::string(e.what()) + "; skipped");
          }
        }
      },
      false);
  return out;
}

void PostgresStore::remove(const std::string& name) {
  fixture::require_model_name(name);
  impl_->run(
      [&](pg::Connection& c) {
        if (c.exec("DELETE FROM models WHERE name = $1", {{name}}).affected() == 0)
          throw no_model(name);
        impl_->notify(c, name);
      },
      true);
}

int PostgresStore::add_version(const std::string& name, fixture::FixtureVersion v) {
  fixture::require_model_name(name);
  const std::string geometry = geometry_of(v);
  impl_->run(
      [&](pg::Connection& c) {
        // The row lock serializes writers of this model on every replica until COMMIT.
        const pg::Result r = c.exec(
            "UPDATE models SET versions = versions + 1 WHERE name = $1 RETURNING versions::text",
            {{name}});
        if (r.rows() == 0) throw no_model(name);
        v.version = std::stoi(std::string(r.at(0, 0)));
        c.exec(
            "INSERT INTO fixture_versions (model, version, record, geometry) "
            "VALUES ($1, $2, $3::jsonb, $4)",
            {{name}, {std::to_string(v.version)}, {fixture::version_record(v)}, {geometry, true}});
        impl_->notify(c, name);
      },
      true);
  return v.version;
}

fixture::FixtureVersion PostgresStore::version(const std::string& name, int number) const {
  fixture::require_model_name(name);
  fixture::FixtureVersion v;
  impl_->run(
      [&](pg::Connection& c) {
        const pg::Result r =
            number > 0
                ? c.exec("SELECT record::text, geometry FROM fixture_versions "
                         "WHERE model = $1 AND version = $2",
                         {{name}, {std::to_string(number)}}, true)
                : c.exec("SELECT record::text, geometry FROM fixture_versions "
                         "WHERE model = $1 ORDER BY version DESC LIMIT 1",
                         {{name}}, true);
        if (r.rows() == 0) {
          if (c.exec("SELECT 1 FROM models WHERE name = $1", {{name}}).rows() == 0)
            throw no_model(name);
          throw StoreError(StoreError::Kind::not_found,
                           "model '" + name + "' has no fixture version" +
                               (number > 0 ? " " + std::to_string(number) : ""));
        }
        const std::string where = "model '" + name + "' " +
                                  (number > 0 ? "version " + std::to_string(number) : "latest version");
        read_geometry<v1::FixtureVersion>(r.at(0, 1), where, [&](const v1::FixtureVersion& g) {
          v.mesh = wire::from_proto(g.mesh(), "mesh");
          v.points = wire::from_proto(g.points(), "points");
          v.curve = wire::from_proto(g.curve(), "curve");
        });
        fixture::read_version_record(std::string(r.at(0, 0)), v, where);
      },
      false);
  return v;
}

int PostgresStore::latest_version(const std::string& name) const {
  fixture::require_model_name(name);
  int latest = 0;
  impl_->run(
      [&](pg::Connection& c) {
        const pg::Result r = c.exec("SELECT versions::text FROM models WHERE name = $1", {{name}});
        if (r.rows() == 0) throw no_model(name);
        latest = std::stoi(std::string(r.at(0, 0)));
      },
      false);
  return latest;
}

}  // namespace vfreg::service
