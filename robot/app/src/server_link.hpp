#pragma once
// vfreg-robot's link to vfreg-server, on threads of its own: it takes the model's current fixture
// (or the a-priori model as version 0 when there is none yet), then watches for new versions
// (reconnecting with backoff and resuming after the last one it saw, the robot running on the
// fixture it has while the server is away); each version is built into a FixtureGeometry here and
// published to the loops. A version the data do not pin (fit check suspect) is not rendered, nor
// one that cannot be decoded or fails the fixture check: the one in force stays (at the start,
// the newest earlier version that renders, looking back kLookBack versions at most, else the
// a-priori model). A provisional version (a batch of an exploration under way, issue 29) is never
// rendered either; one this link's own upload made is kept apart for the exploration's planner.
// Uploads run on another thread.

#include <atomic>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "config.hpp"
#include "turned_down.hpp"
#include "vfreg/client/fixture_link.hpp"
#include "vfreg/client/fixture_watch.hpp"
#include "vfreg/robot/model/fixture_slot.hpp"

namespace vfreg::robot::app {

class ServerLink {
 public:
  static constexpr int kLookBack = 16;  // versions looked at before the latest, at the start

  ServerLink(const RobotConfig& config, FixtureSlot& slot, const Placement& placement);
  ~ServerLink();

  bool wait_healthy(double timeout_s);  // true once the server answers SERVING
  void start();
  void stop();

  // Returns at once; see upload_state(). What the upload_*() say is this upload's alone.
  // options.provisional: a batch (its version goes to provisional(), not to the loops).
  void upload(geometry::PointSet scan_mm, const client::UpdateFixtureOptions& options = {});
  enum class Upload { none, running, done, failed };
  Upload upload_state() const { return upload_.load(); }
  double update_seconds() const { return update_seconds_.load(); }
  int uploaded_version() const { return uploaded_version_.load(); }
  // The uploaded version passed the fit check and the fixture check and is (or was) the loops'
  // fixture. Not when its fit check was suspect (upload_suspect()): the version in force stayed.
  bool upload_accepted() const { return upload_accepted_.load(); }
  bool upload_suspect() const { return upload_suspect_.load(); }
  std::string upload_error() const;
  // Its deadline (update_timeout) passed.
  bool upload_timed_out() const { return timed_out_.load(); }

  // The newest provisional version this link's uploads made, task frame (null before the first),
  // with its fit check; a suspect one too (its confidence says how little it knows).
  struct Provisional {
    std::shared_ptr<const FixtureGeometry> geometry;
    api::FitCheck fit_check;
  };
  Provisional provisional() const;

  int versions_seen() const { return versions_seen_.load(); }  // published from the server
  int latest_version() const { return latest_.load(); }
  int disconnects() const { return disconnects_.load(); }  // failed (re)connection attempts
  // The link gave up before it had a fixture (the model is gone, the server refused the call):
  // why, or empty while it has one or is still trying.
  std::string gave_up() const;
  // Versions refused before use (undecodable, or FixtureGeometry::check), each once: the previous
  // one stayed in force.
  int fixtures_refused() const { return refused_.load(); }
  // Versions not rendered because their fit check was suspect; each once, in the order seen:
  // the latest TurnedDown::kListed with their reasons (capped), and how many more came before.
  using Suspect = TurnedDown::Suspect;
  struct SuspectList {
    std::vector<Suspect> latest;
    int earlier = 0;
  };
  int fixtures_suspect() const { return suspect_count_.load(); }
  SuspectList suspect_versions() const;

 private:
  // Checks and hands a version to the loops; true if it is (or already was) in force.
  bool publish(client::FixtureData&& f);
  // Counts and logs a version that is not used, once per version (under publish_mutex_).
  void refuse(int version, const std::string& why);
  void refuse_undecodable(int version, const std::string& why);  // takes publish_mutex_
  std::string in_force() const;  // "version N stays in force", for the logs
  // The starting fixture: the latest version, else start_on_earlier. `latest` is set to the
  // latest version's number. ClientError from the server; false: gave up (or stopped).
  bool start_fixture(int& latest);
  // The newest version before `latest` that renders, at most kLookBack back, else the a-priori
  // model. A NOT_FOUND version is passed over; any other ClientError is thrown.
  bool start_on_earlier(int latest);
  // The a-priori model as version 0, when the server has no version fit to render; false (after
  // give_up) when there is none either.
  bool start_on_model();
  // Keeps a provisional version for provisional() (the newest one only); under publish_mutex_.
  void keep_provisional(client::FixtureData&& f);
  void run();
  void give_up(const std::string& why);

  const RobotConfig& c_;
  FixtureSlot& slot_;
  Placement placement_;
  client::FixtureLink link_;
  std::atomic<bool> stop_{false}, lost_{false}, timed_out_{false}, upload_accepted_{false},
      upload_suspect_{false};
  std::thread watcher_, uploader_;
  std::atomic<Upload> upload_{Upload::none};
  std::atomic<double> update_seconds_{0.0};
  std::atomic<int> uploaded_version_{0}, versions_seen_{0}, latest_{-1}, disconnects_{0},
      refused_{0}, suspect_count_{0};
  Provisional provisional_;  // under publish_mutex_
  TurnedDown turned_down_;            // under publish_mutex_: each is counted and logged once
  mutable std::mutex publish_mutex_;  // the watch and the upload both publish
  mutable std::mutex error_mutex_;
  std::string upload_error_, gave_up_;
};

client::ClientOptions link_options(const RobotConfig& c);

}  // namespace vfreg::robot::app
