#include "recording.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vfreg::robot::app {
namespace {
constexpr const char* kHeader =
    "time_s,behavior,fixture_version,in_contact,fault,master_x,master_y,master_z,slave_x,slave_y,"
    "slave_z,cmd_x,cmd_y,cmd_z,master_fx,master_fy,master_fz,slave_fx,slave_fy,slave_fz";

Behavior behavior_of(const std::string& s) {
  for (Behavior b : {Behavior::hold, Behavior::follow, Behavior::vf, Behavior::scan, Behavior::safe})
    if (s == to_string(b)) return b;
  throw std::runtime_error("unknown behavior '" + s + "'");
}
}  // namespace

RecordingWriter::RecordingWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "w");
  if (!f_) throw std::runtime_error("--record " + path + ": cannot write");
  failed_ = std::fprintf(f_, "%s\n", kHeader) < 0;
}

RecordingWriter::~RecordingWriter() {
  if (f_) std::fclose(f_);
}

void RecordingWriter::add(const RecordSample& r) {
  if (!f_) return;
  const int n = std::fprintf(
      f_,
      "%.4f,%s,%d,%d,%d,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.7g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g\n",
      r.time, to_string(r.behavior), r.fixture_version, r.in_contact ? 1 : 0, r.fault ? 1 : 0,
      r.master_p.x(), r.master_p.y(), r.master_p.z(), r.slave_p.x(), r.slave_p.y(), r.slave_p.z(),
      r.slave_cmd.x(), r.slave_cmd.y(), r.slave_cmd.z(), r.master_force.x(), r.master_force.y(),
      r.master_force.z(), r.slave_force.x(), r.slave_force.y(), r.slave_force.z());
  failed_ |= n < 0;
}

void RecordingWriter::close() {
  if (!f_) return;
  failed_ |= std::fflush(f_) != 0;
  failed_ |= std::fclose(f_) != 0;
  f_ = nullptr;
  if (failed_) throw std::runtime_error("--record " + path_ + ": write failed");
}

void write_recording(const std::string& path, const std::vector<RecordSample>& rows) {
  RecordingWriter w(path);
  for (const RecordSample& r : rows) w.add(r);
  w.close();
}

std::vector<RecordSample> read_recording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot read");
  std::string line;
  if (!std::getline(in, line) || line != kHeader)
    throw std::runtime_error(path + ": not a vfreg-robot recording (header)");
  std::vector<RecordSample> rows;
  for (int n = 2; std::getline(in, line); ++n) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (f.size() != 20) throw std::runtime_error(path + ":" + std::to_string(n) + ": 20 fields expected");
    try {
      RecordSample r;
      r.time = std::stod(f[0]);
      r.behavior = behavior_of(f[1]);
      r.fixture_version = std::stoi(f[2]);
      r.in_contact = f[3] == "1";
      r.fault = f[4] == "1";
      double v[15];
      for (int i = 0; i < 15; ++i) v[i] = std::stod(f[5 + i]);
      r.master_p = Vec3(v[0], v[1], v[2]);
      r.slave_p = Vec3(v[3], v[4], v[5]);
      r.slave_cmd = Vec3(v[6], v[7], v[8]);
      r.master_force = Vec3(v[9], v[10], v[11]);
      r.slave_force = Vec3(v[12], v[13], v[14]);
      rows.push_back(r);
    } catch (const std::logic_error& e) {
      throw std::runtime_error(path + ":" + std::to_string(n) + ": " + e.what());
    }
  }
  return rows;
}

}  // namespace vfreg::robot::app
