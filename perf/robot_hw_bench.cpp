// The hardware backends' costs. On the control threads, per cycle: a dVRK arm's read() +
// servo_jp() + write() and the stage client's, against the 1 kHz LLC's 1 ms — they touch only
// latest-value buffers (plus the PSM's kinematics once per new measured_js, timed apart). On the backends' own I/O threads, per datagram: parsing the streamer's
// JSON (a PSM measured_js, a pose), encoding servo_jp / servo_ci, and the stage protocol's
// fixed-size decode — against the streamer's 2 ms period and the stage's 1 ms.
//
//   robot_hw_bench [--benchmark_min_time=0.2]

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

#include "vfreg/robot/hw/cartesian/stage_client.hpp"
#include "vfreg/robot/hw/cartesian/stage_protocol.hpp"
#include "vfreg/robot/hw/dvrk/psm_arm.hpp"
#include "vfreg/robot/hw/dvrk/streamer_json.hpp"
#include "vfreg/robot/hw/net/udp.hpp"

using namespace vfreg::robot;

namespace {

// As the streamer writes them (%.17g numbers, sorted keys).
const std::string kPsmJs =
    R"({"measured_js":{"AutomaticTimestamp":false,"Effort":[0,0,0,0,0,0],"Name":["yaw","pitch",)"
    R"("insertion","roll","wrist_pitch","wrist_yaw"],"Position":[0.10000000000000001,)"
    R"(-0.20000000000000001,0.12,0.29999999999999999,-0.40000000000000002,0.5],)"
    R"("Timestamp":1234.5678901234567,"Valid":true,"Velocity":[0.001,0.002,0.0001,0.003,0.004,0.005]}})"
    "\n";
const std::string kPsmCp =
    R"({"measured_cp":{"AutomaticTimestamp":false,"MovingFrame":"PSM1","Position":{"Rotation":)"
    R"([[0.99999999999999989,0,0],[0,0.99999999999999989,0],[0,0,1]],"Translation":)"
    R"([0.012345678901234567,-0.023456789012345678,-0.13456789012345678]},"ReferenceFrame":"PSM1_base",)"
    R"("Timestamp":1234.5678901234567,"Valid":true}})";

void BM_ParseMeasuredJs(benchmark::State& state) {
  dvrk::ArmFeedback fb;
  for (auto _ : state) benchmark::DoNotOptimize(dvrk::parse_datagram(kPsmJs, fb));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * kPsmJs.size()));
}
BENCHMARK(BM_ParseMeasuredJs);

void BM_ParseMeasuredCp(benchmark::State& state) {
  dvrk::ArmFeedback fb;
  for (auto _ : state) benchmark::DoNotOptimize(dvrk::parse_datagram(kPsmCp, fb));
}
BENCHMARK(BM_ParseMeasuredCp);

void BM_EncodeServoJp(benchmark::State& state) {
  JointVector g = JointVector::Constant(0.123456789), v = JointVector::Constant(-0.00123);
  for (auto _ : state) benchmark::DoNotOptimize(dvrk::encode_servo_jp(g, v, 6));
}
BENCHMARK(BM_EncodeServoJp);

void BM_EncodeServoCi(benchmark::State& state) {
  ImpedanceSpec s;
  s.enabled = true;
  s.R_c = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  s.p_c = Vec3(0.01, -0.36, -0.13);
  s.k_pos = s.k_neg = Vec3(-100, -100, -300);
  s.b_pos = s.b_neg = Vec3(-2, -2, -5);
  for (auto _ : state) benchmark::DoNotOptimize(dvrk::encode_servo_ci(s));
}
BENCHMARK(BM_EncodeServoCi);

void BM_StageFeedbackDecode(benchmark::State& state) {
  cartesian::Feedback f;
  f.position_valid = true;
  const cartesian::FeedbackBytes b = cartesian::encode(f);
  for (auto _ : state) benchmark::DoNotOptimize(cartesian::decode_feedback(b.data(), b.size()));
}
BENCHMARK(BM_StageFeedbackDecode);

// The control side of one cycle, against an enabled arm whose state came in one datagram (and
// stays fresh: stale_s is long): servo_jp is taken and written to the send thread's buffer.
void BM_DvrkPsmCycle(benchmark::State& state) {
  net::UdpSocket probe;  // a free loopback port for the link to listen on
  probe.bind(net::resolve("127.0.0.1", 0, "bench"), "bench");
  const int port = probe.local().port();
  probe = net::UdpSocket();
  dvrk::StreamerLinkOptions o;
  o.listen = "127.0.0.1:" + std::to_string(port);
  o.stale_s = 1e6;
  dvrk::DvrkPsm psm(o);
  psm.start();
  net::UdpSocket console;
  const net::Endpoint to = net::resolve("127.0.0.1", port, "bench");
  const std::string op = R"({"operating_state":{"IsBusy":false,"IsHomed":true,"State":"ENABLED","Timestamp":1,"Valid":true}})";
  while (!psm.not_ready_reason().empty()) {
    console.send_to(kPsmJs.data(), kPsmJs.size(), to);
    console.send_to(op.data(), op.size(), to);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  JointVector goal = JointVector::Zero();
  goal.head<6>() << 0.1, -0.2, 0.12, 0.3, -0.4, 0.5;
  for (auto _ : state) {
    psm.read(0.0);
    benchmark::DoNotOptimize(psm.measured_cp());
    if (psm.servo_jp(goal) != Status::ok) state.SkipWithError("servo_jp refused");
    psm.write(0.0);
  }
  psm.stop();
}
BENCHMARK(BM_DvrkPsmCycle);

// The same for the stage client, against a peer that sent one feedback record (ENABLED, homed).
void BM_StageClientCycle(benchmark::State& state) {
  net::UdpSocket peer;
  peer.bind(net::resolve("127.0.0.1", 0, "bench"), "bench");
  cartesian::StageClientOptions o;
  o.address = peer.local().str();
  o.stale_s = 1e6;
  cartesian::StageClient stage(o);
  stage.start();
  std::uint8_t buf[256];
  net::Endpoint client;
  peer.set_receive_timeout(1.0);
  if (peer.receive(buf, sizeof buf, &client) < 0) state.SkipWithError("no keep-alive from the client");
  cartesian::Feedback f;
  f.state = OperatingState::enabled;
  f.homed = f.force_valid = f.position_valid = true;
  f.time = 1.0;
  const cartesian::FeedbackBytes b = cartesian::encode(f);
  while (!stage.not_ready_reason().empty()) {
    peer.send_to(b.data(), b.size(), client);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  for (auto _ : state) {
    stage.read(0.0);
    benchmark::DoNotOptimize(stage.force().measured_cf());
    if (stage.servo_cv(linear_twist(Vec3(0.01, 0, 0))) != Status::ok) state.SkipWithError("servo_cv refused");
    stage.write(0.0);
  }
  stage.stop();
}
BENCHMARK(BM_StageClientCycle);

// What a new measured_js costs the PSM's read() on top: its pose and twist from the joints.
void BM_PsmKinematicsPerSample(benchmark::State& state) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q;
  q << 0.1, -0.2, 0.12, 0.3, -0.4, 0.5;
  Pose T;
  for (auto _ : state) benchmark::DoNotOptimize(k.jacobian(q, &T));
}
BENCHMARK(BM_PsmKinematicsPerSample);

}  // namespace

BENCHMARK_MAIN();
