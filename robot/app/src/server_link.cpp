#include "server_link.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>

#include "config.hpp"
#include "vfreg/client/undecodable_version.hpp"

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
  // The watch and the upload both bring a version: in force already, or turned down already
  // (counted and logged the first time).
  if (version != 0 && version == latest_.load()) return true;
  if (version != 0 && turned_down_.contains(version)) return false;
  // An exploration's batch is never rendered; its planner reads the ones its own uploads made
  // (upload()), not a version the watch brings from an earlier run or another client.
  if (f.provisional) return false;
  // A registration the data do not pin is not rendered as a firm fixture (issue 33).
  if (f.fit_check.suspect()) {
    const std::string reason =
        cap_reason(f.fit_check.reason.empty() ? "no reason given" : f.fit_check.reason,
                   TurnedDown::kReasonBytes);
    if (turned_down_.suspect(version, reason)) {
      suspect_count_.fetch_add(1);
      spdlog::error("fixture version {} of '{}' is suspect ({}): not rendered; {}", version,
                    c_.model, reason, in_force());
    }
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

void ServerLink::keep_provisional(client::FixtureData&& f) {
  const int version = f.version;
  if (provisional_.geometry && provisional_.geometry->version >= version) return;  // seen
  if (const std::string why = FixtureGeometry::check(f.mesh, f.curve, f.curve_confidence_mm);
      !why.empty()) {
    refuse(version, why);
    return;
  }
  try {
    provisional_.geometry = FixtureGeometry::build(version, std::move(f.mesh), f.curve,
                                                   f.curve_confidence_mm, placement_);
  } catch (const std::exception& e) {
    refuse(version, e.what());
    return;
  }
  provisional_.fit_check = f.fit_check;
  spdlog::debug("provisional version {} of '{}' ({}): for the exploration, not rendered", version,
                c_.model, api::to_string(f.fit_check.verdict));
}

ServerLink::Provisional ServerLink::provisional() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  return provisional_;
}

void ServerLink::refuse(int version, const std::string& why) {
  if (!turned_down_.refuse(version)) return;
  refused_.fetch_add(1);
  spdlog::error("fixture version {} of '{}' refused: {}; {}", version, c_.model, why, in_force());
}

void ServerLink::refuse_undecodable(int version, const std::string& why) {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  refuse(version, why);
}

std::string ServerLink::in_force() const {
  const int v = latest_.load();
  return v < 0 ? std::string("no version is in force yet")
               : "version " + std::to_string(v) + " stays in force";
}

ServerLink::SuspectList ServerLink::suspect_versions() const {
  std::lock_guard<std::mutex> lock(publish_mutex_);
  const auto& l = turned_down_.listed();
  return {{l.begin(), l.end()}, turned_down_.suspect_not_listed()};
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

bool ServerLink::start_fixture(int& latest) {
  try {
    client::FixtureData f = link_.get_fixture(c_.model, 0);
    latest = f.version;
    if (publish(std::move(f))) return true;
  } catch (const client::UndecodableVersion& e) {  // as the watch: refused, and look further
    latest = e.version();
    refuse_undecodable(e.version(), e.what());
  }
  return start_on_earlier(latest);
}

bool ServerLink::start_on_earlier(int latest) {
  // "It keeps the previous version": the newest earlier one fit to render.
  // Provisional versions (an exploration's batches) are passed over without counting: one
  // adaptive exploration makes one a touch.
  int looked = 0, oldest = latest;
  for (int v = latest - 1; v >= 1 && looked < kLookBack; --v) {
    if (stop_.load()) return false;
    oldest = v;
    try {
      client::FixtureData f = link_.get_fixture(c_.model, v);
      if (f.provisional) continue;
      ++looked;
      if (publish(std::move(f))) {
        spdlog::warn(
            "fixture of '{}': the latest version ({}) is not rendered; starting on version {}, "
            "the newest earlier one that renders",
            c_.model, latest, v);
        return true;
      }
    } catch (const client::UndecodableVersion& e) {
      refuse_undecodable(e.version(), e.what());
    } catch (const client::ClientError& e) {
      if (e.code() != grpc::StatusCode::NOT_FOUND) throw;  // run() retries or gives up
    }
  }
  if (latest <= 1)
    spdlog::warn(
        "fixture of '{}': the latest version ({}) is not rendered and there is none before it; "
        "starting on the a-priori model (version 0)",
        c_.model, latest);
  else
    spdlog::warn(
        "fixture of '{}': the latest version ({}) is not rendered, nor is any of the {} before "
        "it (at most {} are looked at); starting on the a-priori model (version 0)",
        c_.model, latest, latest - oldest, kLookBack);
  return start_on_model();
}

void ServerLink::run() {
  int after = 0;
  // The starting fixture (start_fixture), or the a-priori model while there is no version.
  while (!stop_.load() && latest_.load() < 0) {
    try {
      if (!start_fixture(after)) return;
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
    refuse_undecodable(version, why);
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

void ServerLink::upload(geometry::PointSet scan_mm, const client::UpdateFixtureOptions& options) {
  if (uploader_.joinable()) uploader_.join();
  // This upload's outcome alone: nothing of the previous one's (exploration uploads batches).
  upload_accepted_.store(false);
  upload_suspect_.store(false);
  timed_out_.store(false);
  uploaded_version_.store(0);
  update_seconds_.store(0.0);
  {
    std::lock_guard<std::mutex> lock(error_mutex_);
    upload_error_.clear();
  }
  upload_.store(Upload::running);
  uploader_ = std::thread([this, options, scan = std::move(scan_mm)] {
    const auto t0 = std::chrono::steady_clock::now();
    try {
      client::FixtureData f = link_.update_fixture(c_.model, scan, {}, &stop_, options);  // stop() cancels
      update_seconds_.store(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      uploaded_version_.store(f.version);
      upload_suspect_.store(f.fit_check.suspect());
      if (f.provisional) {
        std::lock_guard<std::mutex> lock(publish_mutex_);
        keep_provisional(std::move(f));
      } else {
        upload_accepted_.store(publish(std::move(f)));  // if the watch has not brought it already
      }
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
