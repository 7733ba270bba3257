#pragma once
// The robot's link to vfreg-server: the wire API and nothing of the registration engine or the
// fixture pipeline (vfreg-robot links this, never vfreg_client). Geometry arrives as vfreg's plain
// types, in the files' millimetres; every message is checked (WireError names the field). Not
// real-time code: it blocks on the network and allocates, on its own thread.

#include <atomic>
#include <functional>
#include <string>

#include "vfreg/client/channel.hpp"
#include "vfreg/client/fixture_data.hpp"
#include "vfreg/client/fixture_watch.hpp"
#include "vfreg/client/update_options.hpp"

namespace vfreg::client {

struct LinkWatchOptions : WatchOptions {
  // Told of each version the wire cannot decode (a bad index, a confidence of the wrong
  // length, a fit verdict this build does not know); the watch skips it and goes on.
  std::function<void(int version, const std::string& why)> on_bad_version;
};

struct UpdateProgress {
  int iteration = 0;
  double sigma2 = 0.0;
};

class FixtureLink {
 public:
  explicit FixtureLink(ClientOptions options);
  ~FixtureLink();

  bool health();  // the server answers SERVING
  // The a-priori model as version 0: its mesh and C_a.
  FixtureData model(const std::string& name);
  // version 0: the latest. ClientError(NOT_FOUND) when there is none; UndecodableVersion
  // (undecodable_version.hpp) for one the wire cannot decode.
  FixtureData get_fixture(const std::string& name, int version = 0);
  // Uploads an exploration set (mm, contact normals where known) and waits for the new version.
  // `cancel` set: the call is cancelled at the next progress event (the server stops the job).
  // options.provisional: a batch of an exploration under way (its version marked provisional).
  FixtureData update_fixture(const std::string& name, const geometry::PointSet& scan,
                             const std::function<void(const UpdateProgress&)>& progress = {},
                             const std::atomic<bool>* cancel = nullptr,
                             const UpdateFixtureOptions& options = {});
  // Delivers each version after `after_version` in order until on_version returns false or
  // options.stop is set, through watch_versions (fixture_watch.hpp): a lost stream reconnects
  // with backoff and resumes after the last version; a permanent error ends it (thrown), as does
  // an exception from on_version (rethrown once the stream is closed). Returns the last version.
  int watch(const std::string& name, int after_version,
            const std::function<bool(FixtureData&&)>& on_version,
            const LinkWatchOptions& options = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfreg::client
