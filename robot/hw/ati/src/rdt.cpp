#include "vfreg/robot/hw/ati/rdt.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

namespace vfreg::robot::ati {
namespace {

void put16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 8);
  p[1] = static_cast<std::uint8_t>(v);
}
void put32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}
std::uint16_t get16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}
std::uint32_t get32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

}  // namespace

std::array<std::uint8_t, kRequestBytes> encode_request(RdtCommand command,
                                                       std::uint32_t sample_count) {
  std::array<std::uint8_t, kRequestBytes> b{};
  put16(b.data(), kRdtHeader);
  put16(b.data() + 2, static_cast<std::uint16_t>(command));
  put32(b.data() + 4, sample_count);
  return b;
}

std::optional<RdtRequest> decode_request(const std::uint8_t* data, std::size_t size) {
  if (size != kRequestBytes || get16(data) != kRdtHeader) return std::nullopt;
  return RdtRequest{get16(data + 2), get32(data + 4)};
}

std::array<std::uint8_t, kRecordBytes> encode_record(const RdtRecord& r) {
  std::array<std::uint8_t, kRecordBytes> b{};
  put32(b.data(), r.rdt_sequence);
  put32(b.data() + 4, r.ft_sequence);
  put32(b.data() + 8, r.status);
  for (int i = 0; i < 6; ++i) put32(b.data() + 12 + 4 * i, static_cast<std::uint32_t>(r.counts[i]));
  return b;
}

std::optional<RdtRecord> decode_record(const std::uint8_t* data, std::size_t size) {
  if (size != kRecordBytes) return std::nullopt;
  RdtRecord r;
  r.rdt_sequence = get32(data);
  r.ft_sequence = get32(data + 4);
  r.status = get32(data + 8);
  for (int i = 0; i < 6; ++i) r.counts[i] = static_cast<std::int32_t>(get32(data + 12 + 4 * i));
  return r;
}

Calibration read_calibration_xml(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  auto element = [&](const char* name) -> std::optional<std::string> {
    const std::regex re(std::string("<") + name + R"(\s*>\s*([^<]*?)\s*</)" + name + R"(\s*>)");
    std::smatch m;
    if (!std::regex_search(xml, m, re)) return std::nullopt;
    return m[1].str();
  };
  auto number = [&](const char* name) {
    const auto v = element(name);
    if (!v) throw std::runtime_error(path + ": no <" + name + "> element");
    try {
      std::size_t used = 0;
      const double x = std::stod(*v, &used);
      if (used != v->size() || !(x > 0.0) || !std::isfinite(x)) throw std::invalid_argument(*v);
      return x;
    } catch (const std::exception&) {
      throw std::runtime_error(path + ": <" + name + "> '" + *v + "' is not a positive number");
    }
  };
  Calibration c;
  c.counts_per_force = number("cfgcpf");
  c.counts_per_torque = number("cfgcpt");
  if (const auto fu = element("scfgfu")) {
    if (*fu == "N") c.force_unit_N = 1.0;
    else if (*fu == "lbf") c.force_unit_N = 4.4482216152605;
    else if (*fu == "kN") c.force_unit_N = 1000.0;
    else throw std::runtime_error(path + ": <scfgfu> '" + *fu + "' is not N, kN or lbf");
  }
  if (const auto tu = element("scfgtu")) {
    if (*tu == "Nm" || *tu == "N-m") c.torque_unit_Nm = 1.0;
    else if (*tu == "Nmm" || *tu == "N-mm") c.torque_unit_Nm = 1e-3;
    else if (*tu == "lbf-in") c.torque_unit_Nm = 0.1129848290276167;
    else if (*tu == "lbf-ft") c.torque_unit_Nm = 1.3558179483314004;
    else throw std::runtime_error(path + ": <scfgtu> '" + *tu + "' is not Nm, Nmm, lbf-in or lbf-ft");
  }
  return c;
}

Wrench to_wrench(const RdtRecord& r, const Calibration& c) {
  Wrench w;
  const double f = c.force_unit_N / c.counts_per_force, t = c.torque_unit_Nm / c.counts_per_torque;
  for (int i = 0; i < 3; ++i) {
    w.force[i] = r.counts[i] * f;
    w.torque[i] = r.counts[3 + i] * t;
  }
  return w;
}

std::array<std::int32_t, 6> to_counts(const Wrench& w, const Calibration& c) {
  std::array<std::int32_t, 6> out{};
  const double f = c.counts_per_force / c.force_unit_N, t = c.counts_per_torque / c.torque_unit_Nm;
  for (int i = 0; i < 3; ++i) {
    out[i] = static_cast<std::int32_t>(std::lround(w.force[i] * f));
    out[3 + i] = static_cast<std::int32_t>(std::lround(w.torque[i] * t));
  }
  return out;
}

Wrench to_tip(const Wrench& s, const Pose& T_sensor_tip) {
  const Mat3 R = T_sensor_tip.linear();
  const Vec3 p = T_sensor_tip.translation();
  return {R.transpose() * s.force, R.transpose() * (s.torque - p.cross(s.force))};
}

}  // namespace vfreg::robot::ati
