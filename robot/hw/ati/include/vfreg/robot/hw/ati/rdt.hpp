#pragma once
// ATI Net F/T Raw Data Transfer (RDT) over UDP (Net F/T manual, section 10; REFERENCE.md): the
// 8-byte request, the 36-byte record, the calibration that turns counts into N and N·m, and the
// sequence bookkeeping that finds lost and out-of-order records. All big-endian on the wire.
// Encoding and decoding are RT-safe (no allocation); reading a calibration file is not.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "vfreg/robot/hw/net/sequence.hpp"
#include "vfreg/robot/hw/types.hpp"

namespace vfreg::robot::ati {

constexpr std::uint16_t kRdtHeader = 0x1234;
constexpr std::size_t kRequestBytes = 8;
constexpr std::size_t kRecordBytes = 36;
constexpr int kDefaultPort = 49152;

enum class RdtCommand : std::uint16_t {
  stop = 0x0000,
  start_realtime = 0x0002,
  start_buffered = 0x0003,
  set_bias = 0x0042,
};

struct RdtRequest {
  std::uint16_t command = 0;
  std::uint32_t sample_count = 0;  // 0: endless
};

struct RdtRecord {
  std::uint32_t rdt_sequence = 0;  // per datagram sent
  std::uint32_t ft_sequence = 0;   // per sample the sensor took
  std::uint32_t status = 0;        // 0: healthy
  std::array<std::int32_t, 6> counts{};  // Fx Fy Fz Tx Ty Tz
};

std::array<std::uint8_t, kRequestBytes> encode_request(RdtCommand command,
                                                       std::uint32_t sample_count = 0);
// nullopt unless `size` is 8 and the header is 0x1234.
std::optional<RdtRequest> decode_request(const std::uint8_t* data, std::size_t size);
std::array<std::uint8_t, kRecordBytes> encode_record(const RdtRecord& r);
// nullopt unless `size` is exactly 36.
std::optional<RdtRecord> decode_record(const std::uint8_t* data, std::size_t size);

// Counts per unit of force and torque, and what those units are in SI.
struct Calibration {
  double counts_per_force = 1'000'000.0;   // counts per force unit
  double counts_per_torque = 1'000'000.0;  // counts per torque unit
  double force_unit_N = 1.0;               // N per force unit (lbf: 4.448)
  double torque_unit_Nm = 1.0;             // N·m per torque unit (N·mm: 0.001)
};

// The sensor's own netftapi2.xml (cfgcpf, cfgcpt, and the units scfgfu, scfgtu where given).
// Throws std::runtime_error naming the file and the element that is missing or wrong.
Calibration read_calibration_xml(const std::string& path);

// The record's wrench in SI, sensor frame. RT-safe.
Wrench to_wrench(const RdtRecord& r, const Calibration& c);
// Counts of a wrench (the inverse, rounded), for a peer that simulates a sensor.
std::array<std::int32_t, 6> to_counts(const Wrench& w, const Calibration& c);

// A wrench measured at the sensor's origin, moved to the tool tip at T_sensor_tip and expressed in
// the tip's frame: f_t = Rᵀ·f, τ_t = Rᵀ·(τ − p × f). RT-safe.
Wrench to_tip(const Wrench& at_sensor, const Pose& T_sensor_tip);

// Lost and out-of-order records from their RDT sequence numbers (net/sequence.hpp).
using net::SequenceTracker;

}  // namespace vfreg::robot::ati
