// The ATI Net F/T backend against a fake sensor on loopback: the wire format field by field, the
// calibration file, the tool transform, and the stream's faults (loss, reordering, garbage, a
// status word, silence).

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "fake_net_ft.hpp"
#include "vfreg/robot/hw/ati/net_ft.hpp"

namespace vfreg::robot::ati {
namespace {

using namespace std::chrono_literals;

// Reads the sensor for `d` at 1 kHz from this thread, as a loop would.
void read_for(NetFtSensor& s, std::chrono::milliseconds d) {
  const auto end = std::chrono::steady_clock::now() + d;
  double t = 0.0;
  while (std::chrono::steady_clock::now() < end) {
    s.read(t += 0.001);
    std::this_thread::sleep_for(1ms);
  }
}

TEST(AtiRdt, RequestIsEightBigEndianBytes) {
  const auto b = encode_request(RdtCommand::start_realtime, 0x01020304);
  const std::array<std::uint8_t, 8> want{0x12, 0x34, 0x00, 0x02, 0x01, 0x02, 0x03, 0x04};
  EXPECT_EQ(b, want);
  const auto bias = encode_request(RdtCommand::set_bias);
  EXPECT_EQ(bias[3], 0x42);
  const auto r = decode_request(b.data(), b.size());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->command, 2);
  EXPECT_EQ(r->sample_count, 0x01020304u);
  std::array<std::uint8_t, 8> bad = b;
  bad[0] = 0x13;
  EXPECT_FALSE(decode_request(bad.data(), bad.size()));
  EXPECT_FALSE(decode_request(b.data(), 7));
}

TEST(AtiRdt, RecordRoundTripsWithNegativeCounts) {
  RdtRecord r;
  r.rdt_sequence = 0xA1B2C3D4;
  r.ft_sequence = 7;
  r.status = 0x80000000;
  r.counts = {-1, 2, -3000000, 4, -5, 2147483647};
  const auto b = encode_record(r);
  EXPECT_EQ(b[0], 0xA1);  // big-endian
  EXPECT_EQ(b[3], 0xD4);
  EXPECT_EQ(b[12], 0xFF);  // Fx = -1
  EXPECT_EQ(b[15], 0xFF);
  const auto d = decode_record(b.data(), b.size());
  ASSERT_TRUE(d);
  EXPECT_EQ(d->rdt_sequence, r.rdt_sequence);
  EXPECT_EQ(d->status, r.status);
  EXPECT_EQ(d->counts, r.counts);
  EXPECT_FALSE(decode_record(b.data(), 35));
  EXPECT_FALSE(decode_record(b.data(), 0));
}

TEST(AtiRdt, CountsBecomeNewtonsAndTheToolTransformMovesTheWrench) {
  const Calibration c{1000000.0, 1000.0, 1.0, 1e-3};  // counts per N and per N·mm
  RdtRecord r;
  r.counts = {1500000, -250000, 3000000, 2000, 0, -500};
  const Wrench w = to_wrench(r, c);
  EXPECT_DOUBLE_EQ(w.force.x(), 1.5);
  EXPECT_DOUBLE_EQ(w.force.y(), -0.25);
  EXPECT_DOUBLE_EQ(w.torque.x(), 0.002);   // 2 N·mm
  EXPECT_DOUBLE_EQ(w.torque.z(), -0.0005);
  EXPECT_EQ(to_counts(w, c), r.counts);
  // A tip 0.1 m along the sensor's z, turned 90° about z: a pure push along x at the sensor is
  // a push along -y in the tip frame, and the torque about the tip loses p × f.
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();
  T.translation() = Vec3(0, 0, 0.1);
  const Wrench tip = to_tip({Vec3(1, 0, 0), Vec3(0, 0.1, 0)}, T);
  EXPECT_NEAR(tip.force.y(), -1.0, 1e-12);
  EXPECT_NEAR(tip.torque.norm(), 0.0, 1e-12);  // τ − p × f = (0, 0.1, 0) − (0, 0.1, 0)
}

TEST(AtiRdt, SequenceTrackerCountsLossAndReordering) {
  SequenceTracker s;
  EXPECT_TRUE(s.accept(10));
  EXPECT_TRUE(s.accept(11));
  EXPECT_TRUE(s.accept(14));  // 12 and 13 missing
  EXPECT_EQ(s.lost(), 2u);
  EXPECT_FALSE(s.accept(13));  // late: not lost after all, but not used
  EXPECT_EQ(s.lost(), 1u);
  EXPECT_EQ(s.reordered(), 1u);
  EXPECT_FALSE(s.accept(14));  // a repeat
  // A jump back past the window is a peer that started again: taken, and counted as a restart.
  SequenceTracker peer(100);
  for (std::uint32_t i = 5000; i < 5010; ++i) EXPECT_TRUE(peer.accept(i));
  EXPECT_FALSE(peer.accept(4950));  // late, within the window
  EXPECT_TRUE(peer.accept(1));
  EXPECT_EQ(peer.restarts(), 1u);
  EXPECT_TRUE(peer.accept(2));
  EXPECT_FALSE(peer.accept(2));
  EXPECT_FALSE(peer.accept(5011));  // a straggler of the old stream: not taken, not a loss
  EXPECT_EQ(peer.lost(), 0u);
  EXPECT_TRUE(peer.accept(3));
  EXPECT_EQ(peer.restarts(), 1u);
  SequenceTracker wrap;  // numbering wraps modulo 2³²
  EXPECT_TRUE(wrap.accept(0xFFFFFFFFu));
  EXPECT_TRUE(wrap.accept(0));
  EXPECT_EQ(wrap.lost(), 0u);
}

TEST(AtiRdt, CalibrationFileNamesWhatIsWrong) {
  const auto dir = std::filesystem::temp_directory_path() / ("vfreg_ati_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const Calibration c = read_calibration_xml(write(
      "good.xml", "<netft><cfgcpf>1000000</cfgcpf><cfgcpt> 1000 </cfgcpt><scfgfu>N</scfgfu>"
                  "<scfgtu>Nmm</scfgtu></netft>"));
  EXPECT_DOUBLE_EQ(c.counts_per_force, 1e6);
  EXPECT_DOUBLE_EQ(c.counts_per_torque, 1e3);
  EXPECT_DOUBLE_EQ(c.torque_unit_Nm, 1e-3);
  auto error_of = [&](const std::string& text) {
    try {
      read_calibration_xml(write("bad.xml", text));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("<cfgcpt>1000</cfgcpt>").find("<cfgcpf>"), std::string::npos);
  EXPECT_NE(error_of("<cfgcpf>-3</cfgcpf><cfgcpt>1</cfgcpt>").find("not a positive number"),
            std::string::npos);
  EXPECT_NE(error_of("<cfgcpf>1</cfgcpf><cfgcpt>1</cfgcpt><scfgfu>g</scfgfu>").find("<scfgfu>"),
            std::string::npos);
  EXPECT_THROW(read_calibration_xml((dir / "missing.xml").string()), std::runtime_error);
  std::filesystem::remove_all(dir);
}

struct Rig {
  Calibration cal{1000000.0, 1000000.0, 1.0, 1.0};
  testing::FakeNetFt peer{cal};
  NetFtOptions options() const {
    NetFtOptions o;
    o.port = peer.port();
    o.calibration = cal;
    return o;
  }
};

TEST(AtiNetFt, StreamsTheWrenchTheSensorFeels) {
  Rig rig;
  rig.peer.set_wrench({Vec3(0.1, -0.2, 0.7), Vec3(0.001, 0, -0.002)});
  NetFtSensor s(rig.options());
  s.start();
  read_for(s, 1200ms);
  ASSERT_FALSE(s.faulted());
  const StampedWrench w = s.measured_cf();
  EXPECT_GT(w.time, 0.0);
  EXPECT_NEAR(w.wrench.force.z(), 0.7, 1e-6);
  EXPECT_NEAR(w.wrench.force.y(), -0.2, 1e-6);
  EXPECT_NEAR(w.wrench.torque.z(), -0.002, 1e-6);
  const NetFtStats st = s.stats();
  // Loose bounds: the suite runs this beside real-time loops on a 2-core machine.
  EXPECT_GT(st.received, 300u);
  EXPECT_EQ(st.malformed, 0u);
  EXPECT_EQ(st.reordered, 0u);
  EXPECT_GT(st.rate_hz, 300.0);
  EXPECT_LT(st.rate_hz, 1700.0);
  // Bias on command: the sensor zeroes what it feels now.
  s.bias();
  read_for(s, 100ms);
  EXPECT_EQ(rig.peer.biases.load(), 1);
  EXPECT_NEAR(s.measured_cf().wrench.force.norm(), 0.0, 1e-6);
  s.stop();
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(rig.peer.stops.load(), 1);
}

TEST(AtiNetFt, CountsLossReorderingAndGarbageAndKeepsGoing) {
  Rig rig;
  rig.peer.drop_every = 10;
  rig.peer.garbage_every = 50;
  NetFtOptions o = rig.options();
  o.keepalive_s = 0.2;
  NetFtSensor s(o);
  s.start();
  read_for(s, 600ms);
  rig.peer.drop_every = 0;
  rig.peer.swap_pairs = true;
  read_for(s, 400ms);
  const NetFtStats st = s.stats();
  EXPECT_GT(st.lost, 10u);  // about 60 dropped, 200 swapped, 20 garbage when the peer keeps time
  EXPECT_GT(st.reordered, 10u);
  EXPECT_GT(st.malformed, 2u);
  EXPECT_FALSE(s.faulted());
  // A flowing stream is not re-requested: each start would number the records from 1 again.
  EXPECT_EQ(rig.peer.starts.load(), 1);
}

// A sensor that follows the manual numbers its records from 1 on every start request: a stream
// that went quiet is requested again, and the records of the new stream are taken, not dropped
// as late ones.
TEST(AtiNetFt, AStreamRequestedAgainIsTrackedFromItsNewStart) {
  Rig rig;
  NetFtOptions o = rig.options();
  o.keepalive_s = 0.2;
  NetFtSensor s(o);
  s.start();
  read_for(s, 1500ms);  // about 1500 records: past any window of late ones
  ASSERT_FALSE(s.faulted());
  rig.peer.silent = true;
  read_for(s, 400ms);
  EXPECT_TRUE(s.faulted());
  rig.peer.silent = false;
  const std::uint64_t before = s.stats().received;
  read_for(s, 600ms);
  EXPECT_GE(rig.peer.starts.load(), 2);  // requested again after the silence
  EXPECT_FALSE(s.faulted()) << s.not_ready_reason();
  const NetFtStats st = s.stats();
  EXPECT_GT(st.received, before + 200);
  EXPECT_LT(st.reordered, 5u) << "the new stream's records were taken for late ones";
}

TEST(AtiNetFt, StatusWordOrSilenceIsAFault) {
  Rig rig;
  NetFtSensor s(rig.options());
  s.start();
  read_for(s, 200ms);
  ASSERT_FALSE(s.faulted());
  EXPECT_EQ(s.not_ready_reason(), "");
  rig.peer.status = 0x40000000;
  read_for(s, 100ms);
  EXPECT_TRUE(s.faulted());
  EXPECT_EQ(s.measured_cf().time, 0.0);  // invalid, CRTK
  EXPECT_GT(s.stats().status_errors, 0u);
  EXPECT_NE(s.not_ready_reason().find("status word 0x40000000"), std::string::npos) << s.not_ready_reason();
  rig.peer.status = 0;
  read_for(s, 100ms);
  EXPECT_FALSE(s.faulted());
  rig.peer.silent = true;
  read_for(s, 200ms);
  EXPECT_TRUE(s.faulted());
  EXPECT_EQ(s.stats().stale_trips, 1u);
  EXPECT_NE(s.not_ready_reason().find("quiet"), std::string::npos) << s.not_ready_reason();
  rig.peer.silent = false;
  read_for(s, 100ms);
  EXPECT_FALSE(s.faulted());
}

TEST(AtiNetFt, NoSensorThereIsAFaultNotAHang) {
  NetFtOptions o;
  o.port = 9;  // discard: nobody streams
  NetFtSensor s(o);
  s.start();
  read_for(s, 150ms);
  EXPECT_TRUE(s.faulted());
  EXPECT_EQ(s.stats().received, 0u);
  EXPECT_NE(s.not_ready_reason().find("no records yet"), std::string::npos) << s.not_ready_reason();
  NetFtOptions nowhere;
  nowhere.host = "no.such.host.invalid";
  EXPECT_THROW(NetFtSensor{nowhere}, std::runtime_error);
}

}  // namespace
}  // namespace vfreg::robot::ati
