// The hardware backends' costs. On the control threads, per cycle: a dVRK arm's read() +
// servo_jp() + write() and the stage client's, against the 1 kHz LLC's 1 ms — they touch only
// latest-value buffers. On the backends' own I/O threads, per datagram: parsing the streamer's
// JSON (a PSM measured_js, a pose), encoding servo_jp / servo_ci, and the stage protocol's
// fixed-size decode — against the streamer's 2 ms period and the stage's 1 ms.
//
//   robot_hw_bench [--benchmark_min_time=0.2]

#include <benchmark/benchmark.h>

#include "vfreg/robot/hw/cartesian/stage_client.hpp"
#include "vfreg/robot/hw/cartesian/stage_protocol.hpp"
#include "vfreg/robot/hw/dvrk/psm_arm.hpp"
#include "vfreg/robot/hw/dvrk/streamer_json.hpp"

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

// The control side of one cycle: no console is listening; the cost is the same.
void BM_DvrkPsmCycle(benchmark::State& state) {
  dvrk::StreamerLinkOptions o;
  o.listen = "127.0.0.1:0";
  dvrk::DvrkPsm psm(o);
  JointVector goal = JointVector::Zero();
  goal[2] = 0.12;
  for (auto _ : state) {
    psm.read(0.0);
    benchmark::DoNotOptimize(psm.measured_cp());
    benchmark::DoNotOptimize(psm.servo_jp(goal));
    psm.write(0.0);
  }
}
BENCHMARK(BM_DvrkPsmCycle);

void BM_StageClientCycle(benchmark::State& state) {
  cartesian::StageClientOptions o;
  o.address = "127.0.0.1:9";
  cartesian::StageClient stage(o);
  for (auto _ : state) {
    stage.read(0.0);
    benchmark::DoNotOptimize(stage.force().measured_cf());
    benchmark::DoNotOptimize(stage.servo_cv(linear_twist(Vec3(0.01, 0, 0))));
    stage.write(0.0);
  }
}
BENCHMARK(BM_StageClientCycle);

}  // namespace

BENCHMARK_MAIN();
