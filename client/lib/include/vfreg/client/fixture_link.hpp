#pragma once
// The robot's link to vfreg-server: the wire API and nothing of the registration engine or the
// fixture pipeline (vfreg-robot links this, never vfreg_client). Geometry arrives as vfreg's plain
// types, in the files' millimetres; every message is checked (WireError names the field). Not
// real-time code: it blocks on the network and allocates, on its own thread.

#include <atomic>
#include <functional>
#include <string>

#include "vfreg/client/channel.hpp"
#include "vfreg/geometry/mesh.hpp"

namespace vfreg::client {

// One fixture as the robot renders it: the warped mesh, the VF curve, its per-sample estimated
// error (empty when the server gives none) and its version (0: the a-priori model, not yet
// updated).
struct FixtureData {
  std::string name;
  int version = 0;
  geometry::TriangleMesh mesh;          // mm
  geometry::Points curve;               // mm, in order along the curve
  Eigen::VectorXd curve_confidence_mm;  // empty, or one per curve row
};

struct LinkWatchOptions {
  double first_backoff_s = 0.2;  // pause before the first reconnect; doubles up to max
  double max_backoff_s = 5.0;
  const std::atomic<bool>* stop = nullptr;  // set it to end the watch (checked every ~0.1 s)
  // Told of each lost stream (for the robot's log and stats), not of the normal end.
  std::function<void(const std::string& why)> on_disconnect;
  // Told of each version the wire cannot decode (a bad index, a confidence of the wrong
  // length); the watch skips it and goes on.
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
  // version 0: the latest. ClientError(NOT_FOUND) when there is none.
  FixtureData get_fixture(const std::string& name, int version = 0);
  // Uploads an exploration set (mm, contact normals where known) and waits for the new version.
  // `cancel` set: the call is cancelled at the next progress event (the server stops the job).
  FixtureData update_fixture(const std::string& name, const geometry::PointSet& scan,
                             const std::function<void(const UpdateProgress&)>& progress = {},
                             const std::atomic<bool>* cancel = nullptr);
  // Delivers each version after `after_version` in order until on_version returns false or
  // options.stop is set; a lost stream reconnects with backoff and resumes after the last version
  // delivered. Errors other than UNAVAILABLE / DEADLINE_EXCEEDED / INTERNAL end it (thrown), as
  // does an exception from on_version (rethrown once the stream is closed).
  // Returns the last version delivered.
  int watch(const std::string& name, int after_version,
            const std::function<bool(FixtureData&&)>& on_version,
            const LinkWatchOptions& options = {});

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vfreg::client
