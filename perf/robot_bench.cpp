// The cost of each per-cycle robot computation, against its loop's period (500 Hz MLC / TeleOp:
// 2 ms; 1 kHz slave LLC: 1 ms; 1.5 kHz master LLC: 0.67 ms). The VF frames query the phantom
// generator's deformed organ (9,600 triangles at 1 mm cells).
//
//   robot_bench [--benchmark_min_time=0.2]

#include <benchmark/benchmark.h>

#include "vfreg/phantom/phantom.hpp"
#include "vfreg/robot/control/cartesian_mlc.hpp"
#include "vfreg/robot/control/psm_mlc.hpp"
#include "vfreg/robot/control/vf_frames.hpp"
#include "vfreg/robot/control/vf_law.hpp"
#include "vfreg/robot/estimation/contact_estimator.hpp"
#include "vfreg/robot/planning/wrist_optimizer.hpp"
#include "vfreg/robot/sim/contact.hpp"

using namespace vfreg;
using namespace vfreg::robot;

namespace {

const phantom::Phantom& organ() {
  static const phantom::Phantom ph = phantom::make_phantom();
  return ph;
}
const geometry::MeshClosestPoint& surface() {
  static const geometry::MeshClosestPoint s(PhantomContact::deformed_mesh_m(organ()));
  return s;
}
const geometry::Points& curve() {
  static const geometry::Points c = organ().curve_deformed * 1e-3;  // dense: 0.1 mm samples
  return c;
}

Vec3 probe(int i) {
  const Vec3 p = curve().row((i * 37) % curve().rows()).transpose();
  return p + Vec3(0.0005 * std::sin(i), 0.0005 * std::cos(i), 0.001);
}

void BM_SurfaceFrame(benchmark::State& s) {
  int i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(surface_following(surface(), probe(i++)));
}
BENCHMARK(BM_SurfaceFrame);

void BM_CurveFrame(benchmark::State& s) {
  int i = 0;
  CurveFollowingOptions o;
  o.activation_distance_m = 0.01;
  for (auto _ : s) benchmark::DoNotOptimize(curve_following(surface(), curve(), probe(i++), o));
  s.counters["curve_points"] = static_cast<double>(curve().rows());
}
BENCHMARK(BM_CurveFrame);

void BM_Algorithm1(benchmark::State& s) {
  const ImpedanceSpec spec = surface_following(surface(), probe(1));
  int i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(vf_force(spec, probe(i++), Vec3(0.01, 0, 0)));
}
BENCHMARK(BM_Algorithm1);

void BM_ContactEstimator(benchmark::State& s) {
  ContactEstimator e;
  int i = 0;
  for (auto _ : s)
    benchmark::DoNotOptimize(e.update(Vec3(0.01 * std::sin(i++), 0.0, 0.7), Vec3::Zero(), Vec3::Zero()));
}
BENCHMARK(BM_ContactEstimator);

void BM_PsmMlcCycle(benchmark::State& s) {  // admittance + resolved rates (SVD) + goal
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q;
  q << 0.1, -0.1, 0.13, 0.2, 0.1, -0.1;
  PsmMlc mlc(k, q);
  PsmAdmittanceInput in;
  in.T_base_tip = k.forward(q);
  in.command.x_des = in.T_base_tip.translation() + Vec3(0.001, 0, 0);
  in.command.n = Vec3::UnitZ();
  in.command.force_N = 0.7;
  in.hold_orientation = true;
  in.R_des = in.T_base_tip.linear();
  for (auto _ : s) benchmark::DoNotOptimize(mlc.update(in, q, 0.002));
}
BENCHMARK(BM_PsmMlcCycle);

void BM_CartesianMlcCycle(benchmark::State& s) {
  CartesianMlc mlc;
  HybridCommand c;
  c.x_des = Vec3(0.001, 0, 0);
  c.n = Vec3(0.1, 0, 1).normalized();
  c.force_N = 0.7;
  for (auto _ : s) benchmark::DoNotOptimize(mlc.update(c, Vec3::Zero(), Vec3(0, 0, 0.6), true, 0.002));
}
BENCHMARK(BM_CartesianMlcCycle);

void BM_WristOptimizer(benchmark::State& s) {
  const PsmKinematics k = PsmKinematics::large_needle_driver();
  Vec6 q;
  q << 0.1, -0.1, 0.13, 0, 0, 0;
  const Pose T = k.forward(q);
  WristOptimizerOptions o;
  o.iterations = static_cast<int>(s.range(0));
  for (auto _ : s)
    benchmark::DoNotOptimize(optimize_wrist(k, q, T.translation(), -T.linear().col(2), Vec3::UnitX(), o));
}
BENCHMARK(BM_WristOptimizer)->Arg(20)->Arg(200);

void BM_PhantomContact(benchmark::State& s) {
  const PhantomContact c(PhantomContact::deformed_mesh_m(organ()));
  int i = 0;
  for (auto _ : s) benchmark::DoNotOptimize(c.contact(probe(i++), Vec3(0.004, 0, 0)));
}
BENCHMARK(BM_PhantomContact);

}  // namespace

BENCHMARK_MAIN();
