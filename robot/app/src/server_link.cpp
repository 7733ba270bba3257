#include "server_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

#include "config.hpp"

namespace vfreg::robot::app {

client::ClientOptions link_options(const RobotConfig& c) {
  client::ClientOptions o;
  o.target = c.server;
  o.tls_ca = c.tls_ca;
  o.call_timeout_s = 10.0;
  o.job_timeout_s = c.update_timeout_s;  // UpdateFixture's deadline: the server stops the job
  if (!c.token_file.empty()) {
    std::ifstream in(c.token_file);
    if (!in) throw ConfigError("--token-file " + c.token_file + ": cannot read");
    std::getline(in, o.token);
  }
  return o;
}

ServerLink::ServerLink(const RobotConfig& c, FixtureSlot& slot, const Placement& placement)
    : c_(c), slot_(slot), placement_(placement), link_(link_options(c)) {}

ServerLink::~ServerLink() {
  stop();
}

bool ServerLink::wait_healthy(double timeout_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  do {
    if (link_.health()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  } while (std::chrono::steady_clock::now() < end);
  return false;
}

bool ServerLink::publish(client::FixtureData&& f) {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  const int version = f.version;
  // Seen already (the watch and the upload both bring it): counted and logged the first time.
  if (version != 0 && turned_down(version)) return false;
  // A registration the data do not pin is not rendered as a firm fixture (issue 33).
  if (f.fit_check.suspect()) {
    const std::string reason = f.fit_check.reason.empty() ? "no reason given" : f.fit_check.reason;
    suspect_.push_back({version, reason});
    suspect_count_.fetch_add(1);
    spdlog::error("fixture version {} of '{}' is suspect ({}): not rendered; {}", version, c_.model,
                  reason, in_force());
    return false;
  }
  if (version != 0 && version <= latest_.load()) return true;
  // Every version is checked before the loops see it; a bad one changes nothing.
  std::string why = FixtureGeometry::check(f.mesh, f.curve, f.curve_confidence_mm);
  std::shared_ptr<const FixtureGeometry> g;
  if (why.empty()) {
    try {
      g = FixtureGeometry::build(version, std::move(f.mesh), f.curve, f.curve_confidence_mm,
                                 placement_);
    } catch (const std::exception& e) {
      why = e.what();
    }
  }
  if (!g) {
    refuse(version, why);
    return false;
  }
  slot_.publish(std::move(g));
  latest_.store(version);
  lost_.store(false);
  if (version > 0) versions_seen_.fetch_add(1);
  spdlog::info("fixture version {} of '{}' swapped in", version, c_.model);
  return true;
}

void ServerLink::refuse(int version, const std::string& why) {
  if (std::find(refused_versions_.begin(), refused_versions_.end(), version) !=
      refused_versions_.end())
    return;
  refused_versions_.push_back(version);
  refused_.fetch_add(1);
  spdlog::error("fixture version {} of '{}' refused: {}; {}", version, c_.model, why, in_force());
}

bool ServerLink::turned_down(int version) const {
  return std::find(refused_versions_.begin(), refused_versions_.end(), version) !=
             refused_versions_.end() ||
         std::any_of(suspect_.begin(), suspect_.end(),
                     [&](const Suspect& s) { return s.version == version; });
}

std::string ServerLink::in_force() const {
  const int v = latest_.load();
  return v < 0 ? std::string("no version is in force yet")
               : "version " + std::to_string(v) + " stays in force";
}

std::vector<ServerLink::Suspect> ServerLink::suspect_versions() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return suspect_;
}

bool ServerLink::start_on_model() {
  try {
    if (publish(link_.model(c_.model))) return true;
    give_up("the a-priori model of '" + c_.model + "' was refused");
  } catch (const std::exception& e) {
    give_up("model '" + c_.model + "': " + e.what());
  }
  return false;
}

void ServerLink::start() {
  watcher_ = std::thread([this] {
    try {  // no exception from this thread ends the process
      run();
    } catch (const std::exception& e) {
      spdlog::error("server link: {}; running on version {}", e.what(), latest_.load());
    } catch (...) {
      spdlog::error("server link: unknown exception; running on version {}", latest_.load());
    }
  });
}

void ServerLink::run() {
  int after = 0;
  // The starting fixture: the latest version, or the a-priori model while there is none, or
  // while the latest is not fit to render (suspect, or refused by the fixture check).
  while (!stop_.load() && latest_.load() < 0) {
    try {
      client::FixtureData f = link_.get_fixture(c_.model, 0);
      after = f.version;
      if (publish(std::move(f))) break;
      spdlog::warn(
          "fixture of '{}': the latest version ({}) is not rendered; starting on the "
          "a-priori model (version 0)",
          c_.model, after);
      if (!start_on_model()) return;
    } catch (const client::ClientError& e) {
      if (e.code() == grpc::StatusCode::NOT_FOUND) {
        if (!start_on_model()) return;
      } else if (client::transient(e.code())) {  // the watch's retry set, decided once
        spdlog::warn("server link: {} (retrying)", e.what());
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      } else {
        give_up("fixture of '" + c_.model + "': " + e.what());
        return;
      }
    } catch (const std::exception& e) {
      give_up("fixture of '" + c_.model + "': " + e.what());
      return;
    }
  }
  client::LinkWatchOptions w;
  w.stop = &stop_;
  w.first_backoff_s = c_.watch_backoff_s;
  w.on_bad_version = [this](int version, const std::string& why) {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    refuse(version, why);
  };
  w.on_disconnect = [this](const std::string& why) {  // each failed attempt; one warning a loss
    disconnects_.fetch_add(1);
    if (lost_.exchange(true))
      spdlog::debug("fixture watch: still away ({})", why);
    else
      spdlog::warn("fixture watch lost ({}); running on version {} and reconnecting", why,
                   latest_.load());
  };
  try {
    link_.watch(
        c_.model, std::max(after, latest_.load()),
        [this](client::FixtureData&& f) {
          publish(std::move(f));
          return !stop_.load();
        },
        w);
  } catch (const std::exception& e) {
    spdlog::error("fixture watch of '{}' ended: {}", c_.model, e.what());
  }
}

void ServerLink::upload(geometry::PointSet scan_mm) {
  if (uploader_.joinable()) uploader_.join();
  upload_.store(Upload::running);
  uploader_ = std::thread([this, scan = std::move(scan_mm)] {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      client::FixtureData f = link_.update_fixture(c_.model, scan, {}, &stop_);  // stop() cancels
      update_seconds_.store(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      uploaded_version_.store(f.version);
      upload_suspect_.store(f.fit_check.suspect());
      upload_accepted_.store(publish(std::move(f)));  // if the watch has not brought it already
      upload_.store(Upload::done);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      upload_error_ = e.what();
      const auto* ce = dynamic_cast<const client::ClientError*>(&e);
      timed_out_.store(ce && ce->code() == grpc::StatusCode::DEADLINE_EXCEEDED);
      upload_.store(Upload::failed);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex_);
      upload_error_ = "unknown exception";
      upload_.store(Upload::failed);
    }
  });
}

void ServerLink::give_up(const std::string& why) {
  spdlog::error("server link: {}; no fixture", why);
  std::lock_guard<std::mutex> lock(error_mutex_);
  gave_up_ = why;
}

std::string ServerLink::gave_up() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return gave_up_;
}

std::string ServerLink::upload_error() const {
  std::lock_guard<std::mutex> lock(error_mutex_);
  return upload_error_;
}

void ServerLink::stop() {
  stop_.store(true);
  if (watcher_.joinable()) watcher_.join();
  if (uploader_.joinable()) uploader_.join();
}

}  // namespace vfreg::robot::app
