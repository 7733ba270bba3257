#include "backend.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "vfreg/robot/hw/ati/net_ft.hpp"
#include "vfreg/robot/hw/cartesian/stage_client.hpp"
#include "vfreg/robot/hw/dvrk/mtm_arm.hpp"
#include "vfreg/robot/hw/dvrk/psm_arm.hpp"
#include "vfreg/robot/rt/rt_thread.hpp"

namespace vfreg::robot::app {
namespace {

dvrk::StreamerLinkOptions link_options(const RobotConfig& c, const char* name, const char* flag,
                                       const std::string& listen) {
  dvrk::StreamerLinkOptions o;
  o.name = name;
  o.flag = flag;
  o.listen = listen;
  o.stale_s = c.stale_s;
  o.command_rate_hz = c.dvrk_command_rate_hz;
  o.expected_period_s = c.dvrk_period_s;
  o.peer_ip = c.dvrk_peer;
  o.io_priority = c.realtime ? rt::priority::device_io : 0;
  return o;
}

ati::NetFtOptions ati_options(const RobotConfig& c) {
  ati::NetFtOptions o;
  const net::HostPort where = net::split_host_port(c.ati, ati::kDefaultPort, "--ati " + c.ati);
  o.host = where.host;
  o.port = where.port;
  if (!c.ati_calibration.empty()) {
    try {
      o.calibration = ati::read_calibration_xml(c.ati_calibration);
    } catch (const std::exception& e) {
      throw ConfigError(std::string("--ati-calibration: ") + e.what());
    }
  } else {
    o.calibration.counts_per_force = c.ati_counts_per_force;
    o.calibration.counts_per_torque = c.ati_counts_per_torque;
  }
  const auto& t = c.ati_tool;  // the probe tip in the sensor frame: mm and degrees (x, y, z)
  o.T_sensor_tip = Pose::Identity();
  o.T_sensor_tip.linear() = (Eigen::AngleAxisd(t[5] * M_PI / 180, Vec3::UnitZ()) *
                             Eigen::AngleAxisd(t[4] * M_PI / 180, Vec3::UnitY()) *
                             Eigen::AngleAxisd(t[3] * M_PI / 180, Vec3::UnitX()))
                                .toRotationMatrix();
  o.T_sensor_tip.translation() = Vec3(t[0], t[1], t[2]) * 1e-3;
  o.bias_at_start = c.ati_bias;
  o.io_priority = c.realtime ? rt::priority::device_io : 0;
  o.stale_s = c.stale_s;
  return o;
}

// The fields every device's statistics share (LinkStats, StageStats, NetFtStats).
template <class Stats>
nlohmann::json entry(const std::string& name, const Stats& s) {
  return {{"name", name},     {"received", s.received},   {"malformed", s.malformed},
          {"lost", s.lost},   {"reordered", s.reordered}, {"stale_trips", s.stale_trips},
          {"rate_hz", s.rate_hz}};
}

}  // namespace

PsmKinematics psm_tool(const RobotConfig& c) {
  return PsmKinematics::for_tool(c.psm_tool);  // validate() checked the name
}

struct Backend::Devices {
  std::unique_ptr<dvrk::DvrkPsm> psm;
  std::unique_ptr<dvrk::DvrkMtm> mtm;
  std::unique_ptr<cartesian::StageClient> stage;
  std::unique_ptr<ati::NetFtSensor> ft;
};

Backend::Backend(const RobotConfig& c) : d_(std::make_unique<Devices>()) {
  if (c.backend == "dvrk")
    d_->psm = std::make_unique<dvrk::DvrkPsm>(link_options(c, "PSM1", "--dvrk-psm-listen", c.dvrk_psm_listen),
                                              psm_tool(c));
  if (!c.dvrk_mtm_listen.empty())
    d_->mtm = std::make_unique<dvrk::DvrkMtm>(
        link_options(c, "MTMR", "--dvrk-mtm-listen", c.dvrk_mtm_listen),
        c.dvrk_mtm_effort == "jf" ? dvrk::MtmEffort::joint : dvrk::MtmEffort::impedance);
  if (c.backend == "cartesian") {
    cartesian::StageClientOptions o;
    o.address = c.stage;
    o.stale_s = c.stale_s;
    o.io_priority = c.realtime ? rt::priority::device_io : 0;
    d_->stage = std::make_unique<cartesian::StageClient>(o);
  }
  if (!c.ati.empty()) d_->ft = std::make_unique<ati::NetFtSensor>(ati_options(c));
}

Backend::~Backend() { stop(); }

bool Backend::hardware() const { return d_->psm || d_->stage; }

void Backend::start() {
  if (d_->psm) d_->psm->start();
  if (d_->mtm) d_->mtm->start();
  if (d_->stage) d_->stage->start();
  if (d_->ft) d_->ft->start();
}

void Backend::relatch() {
  if (d_->psm) d_->psm->link().relatch();
  if (d_->mtm) d_->mtm->link().relatch();
}

void Backend::stop() {
  if (d_->psm) d_->psm->stop();
  if (d_->mtm) d_->mtm->stop();
  if (d_->stage) d_->stage->stop();
  if (d_->ft) d_->ft->stop();
}

std::string Backend::instrument_mismatch() {
  if (!d_->psm) return {};
  bool checked = false;
  std::string why = d_->psm->instrument_mismatch(0.002, &checked);
  if (!checked)
    spdlog::warn("PSM1: the stream carries no local/measured_cp; the instrument ({}) is not checked",
                 d_->psm->kinematics().tool);
  return why;
}

bool Backend::wait_ready(double timeout_s, std::string* why) {
  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto said = start - std::chrono::seconds(10);
  while (true) {
    std::string reason;
    if (d_->psm && reason.empty()) reason = d_->psm->not_ready_reason();
    if (d_->mtm && reason.empty()) reason = d_->mtm->not_ready_reason();
    if (d_->stage && reason.empty()) reason = d_->stage->not_ready_reason();
    if (d_->ft && reason.empty()) reason = d_->ft->not_ready_reason();
    if (reason.empty()) return true;
    if (why) *why = reason;
    const auto now = clock::now();
    if (now - start > std::chrono::duration<double>(timeout_s)) return false;
    if (now - said > std::chrono::seconds(2)) {
      spdlog::info("waiting for {}", reason);
      said = now;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

MasterArm* Backend::master() { return d_->mtm.get(); }

SlaveArm* Backend::slave() {
  if (d_->psm) return d_->psm.get();
  return d_->stage.get();
}

PsmKinematics Backend::psm_kinematics() const {
  return d_->psm ? d_->psm->kinematics() : PsmKinematics::large_needle_driver();
}

ForceSensor* Backend::sensor() {
  if (d_->ft) return d_->ft.get();
  if (d_->stage) return &d_->stage->force();
  return nullptr;
}

nlohmann::json Backend::devices_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (const dvrk::StreamerLink* l : {d_->psm ? &d_->psm->link() : nullptr, d_->mtm ? &d_->mtm->link() : nullptr}) {
    if (!l) continue;
    const dvrk::LinkStats s = l->stats();
    nlohmann::json e = entry(l->options().name, s);
    e["unknown"] = s.unknown;
    e["oversized"] = s.oversized;
    e["commands_sent"] = s.sent;
    e["send_failures"] = s.send_failures;
    e["encode_failures"] = s.encode_failures;
    e["foreign"] = s.foreign;
    e["holds_sent"] = s.holds_sent;
    e["period_s"] = s.period_s;
    out.push_back(e);
  }
  if (d_->stage) {
    const cartesian::StageStats s = d_->stage->stats();
    nlohmann::json e = entry("stage", s);
    e["commands_sent"] = s.sent;
    e["send_failures"] = s.send_failures;
    out.push_back(e);
  }
  if (d_->ft) {
    const ati::NetFtStats s = d_->ft->stats();
    nlohmann::json e = entry("net_ft", s);
    e["status_errors"] = s.status_errors;
    out.push_back(e);
  }
  return out;
}

}  // namespace vfreg::robot::app
