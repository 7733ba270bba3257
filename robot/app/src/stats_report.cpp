#include "stats_report.hpp"

#include <fstream>

#include "vfreg/robot/rt/cycle_guard.hpp"

namespace vfreg::robot::app {

using nlohmann::json;

namespace {

// The non-empty bins of a duration histogram, for plots: lower edges (µs) and counts.
json histogram_json(const rt::DurationHistogram& h) {
  json edges = json::array(), counts = json::array();
  for (int i = 0; i < rt::DurationHistogram::kBins; ++i) {
    if (const std::uint64_t n = h.bin(i)) {
      edges.push_back(rt::DurationHistogram::lower_edge_us(i));
      counts.push_back(n);
    }
  }
  return {{"lower_edge_us", edges}, {"count", counts}};
}

}  // namespace

json loop_json(const rt::LoopStats& s) {
  const rt::Percentiles l = s.lateness.percentiles(), k = s.compute.percentiles();
  return {{"name", s.name},
          {"rate_hz", s.rate_hz},
          {"cycles", s.cycles.load()},
          {"overruns", s.overruns.load()},
          {"lateness_us", {{"p50", l.p50}, {"p99", l.p99}, {"p999", l.p999}, {"max", l.max}}},
          {"compute_us", {{"p50", k.p50}, {"p99", k.p99}, {"p999", k.p999}, {"max", k.max}}},
          {"lateness_histogram", histogram_json(s.lateness)}};
}

json fault_json(RobotProcess& robot) {
  const rt::FaultLatch& f = robot.fault();
  if (!f.tripped()) return {{"reason", "none"}, {"at_s", nullptr}};
  return {{"reason", rt::to_string(f.reason())},
          {"at_s", static_cast<double>(f.time_ns() - robot.started_ns()) * 1e-9},
          {"source", f.source()}};
}

json safe_stop_json(const SafeStopReport& r) {
  return {{"reason", to_string(r.reason)},
          {"seconds_to_safe", r.seconds_to_safe},
          {"confirmed", r.confirmed},
          {"master_holding", r.master_holding},
          {"slave_holding", r.slave_holding}};
}

json fixture_json(RobotProcess& robot, const ServerLink* link) {
  json suspect = json::array();
  const ServerLink::SuspectList s = link ? link->suspect_versions() : ServerLink::SuspectList{};
  for (const ServerLink::Suspect& v : s.latest)
    suspect.push_back({{"version", v.version}, {"reason", v.reason}});
  return {{"version_in_force", robot.status().fixture_version},  // -1: none
          {"suspect", suspect},
          {"suspect_not_listed", s.earlier},  // suspect before the listed ones (bounded list)
          {"refused", link ? link->fixtures_refused() : 0}};
}

json stats_json(RobotProcess& robot, Backend& backend, const ServerLink* link,
                const SafeStopReport& stopped, const CycleCountsBefore& before,
                const rt::ProcessGrants& granted) {
  const rt::CycleCounts counts = rt::cycle_counts();
  json loops = json::array();
  for (const rt::LoopStats* l : robot.loops()) loops.push_back(loop_json(*l));
  const bool hooks = rt::hooks_installed();
  return {{"clock", rt::to_string(robot.options().clock)},  // sim: no lateness, no overrun to count
          {"loops", loops},
          {"baseline", loop_json(robot.baseline())},
          {"watchdog_trips", robot.fault().trips()},
          {"fault", fault_json(robot)},
          {"safe_stop", safe_stop_json(stopped)},
          {"behaviours_refused", robot.behaviours_refused()},
          {"fixtures_refused", link ? link->fixtures_refused() : 0},
          {"fixtures_suspect", link ? link->fixtures_suspect() : 0},
          {"allocations_in_cycles",
           hooks ? json(counts.allocations - before.allocations) : json(nullptr)},
          {"locks_in_cycles", hooks ? json(counts.locks - before.locks) : json(nullptr)},
          {"fixture_swaps", robot.fixtures().swaps()},
          {"dropped_samples", robot.dropped_samples()},
          {"devices", backend.devices_json()},
          {"granted", {{"mlockall", granted.mlockall}, {"threads", robot.grants()}}}};
}

void write_json(const std::string& path, const json& j) {
  std::ofstream out(path);
  out << j.dump(2) << '\n';
  if (!out) throw std::runtime_error(path + ": cannot write");
}

}  // namespace vfreg::robot::app
