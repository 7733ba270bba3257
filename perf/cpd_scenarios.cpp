// Whole-run CPD scenarios on an organ-like blob bent by a known field: time, iterations, solver,
// accuracy against the truth, peak memory. One scenario per process so the peak RSS is its own.
// Usage: cpd_scenarios MODE M [threads [tolerance]]   (MODE: rigid | affine | nonrigid; N = M + 10
// % outliers)
#include <sys/resource.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "vfreg/geometry/sampling.hpp"
#include "vfreg/phantom/blob.hpp"
#include "vfreg/registration/cpd.hpp"
#include "vfreg/registration/deformable.hpp"

using namespace vfreg;
using geometry::Points;

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s rigid|affine|nonrigid M [threads]\n", argv[0]);
    return 2;
  }
  const std::string mode = argv[1];
  const Eigen::Index M = std::atol(argv[2]);
  const int threads = argc > 3 ? std::atoi(argv[3]) : 2;
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<size_t>(threads));
  const geometry::TriangleMesh mesh = phantom::blob_mesh(6);
  const Points Y = geometry::sample_surface(
                       mesh, {.count = M, .seed = 1, .method = geometry::SamplingMethod::random})
                       .points;
  const geometry::Similarity motion{
      geometry::rotation_about({0.2, 0.3, 1.0}, 0.25), {6.0, -4.0, 3.0}, 1.0};
  // Rigid and affine: the rigid motion; nonrigid: the bend; deformable: both.
  const Points truth = mode == "nonrigid"     ? phantom::bend_blob(Y)
                       : mode == "deformable" ? motion.apply(phantom::bend_blob(Y))
                                              : motion.apply(Y);
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 0.3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  Points X(M + M / 10, 3);
  for (Eigen::Index i = 0; i < M; ++i)
    X.row(i) = truth.row(i) + Eigen::RowVector3d(noise(rng), noise(rng), noise(rng));
  for (Eigen::Index i = M; i < X.rows(); ++i) X.row(i) << u(rng), 0.7 * u(rng), 0.4 * u(rng);

  registration::RegistrationResult r;
  registration::NonrigidOptions o;
  if (argc > 4) o.tolerance = std::atof(argv[4]);
  if (argc > 5) o.solver = registration::parse_solver(argv[5]);
  if (argc > 6) o.wendland_support = std::atof(argv[6]);
  if (o.solver == registration::NonrigidSolver::sparse)
    o.lambda = 200.0;  // Wendland needs a stiffer λ
  if (std::getenv("VFREG_VERBOSE")) {
    o.progress = [&](const registration::IterationInfo& i) {
      std::fprintf(stderr, "  it %3d sigma2 %.6g change %.3g\n", i.iteration, i.sigma2, i.change);
      return true;
    };
  }
  registration::RigidOptions ro;
  static_cast<registration::CommonOptions&>(ro) = o;
  registration::AffineOptions ao;
  static_cast<registration::CommonOptions&>(ao) = o;
  if (mode == "rigid")
    r = registration::register_rigid(X, Y, ro);
  else if (mode == "affine")
    r = registration::register_affine(X, Y, ao);
  else if (mode == "deformable") {
    registration::DeformableOptions d;
    d.progress = o.progress;
    r = registration::register_deformable({X, {}}, {Y, {}}, d);
  } else
    r = registration::register_nonrigid(X, Y, o);
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  const double err = std::sqrt((r.moved - truth).rowwise().squaredNorm().mean());
  std::printf(
      "%-9s M=%-7ld N=%-7ld threads=%d solver=%-8s K=%-4d iters=%-4d total_s=%.3f setup_s=%.3f "
      "estep_s=%.3f mstep_s=%.3f "
      "mstep_ms_per_iter=%.2f truncated=%d pairs=%.3g rms_mm=%.3f peak_MiB=%.0f\n",
      mode.c_str(), static_cast<long>(M), static_cast<long>(X.rows()), threads,
      r.stats.solver.c_str(), r.stats.rank, r.stats.iterations, r.stats.seconds_total,
      r.stats.seconds_setup, r.stats.seconds_estep, r.stats.seconds_mstep,
      1e3 * r.stats.seconds_mstep / std::max(1, r.stats.iterations), r.stats.truncated_iterations,
      static_cast<double>(r.stats.pairs), err, static_cast<double>(ru.ru_maxrss) / 1024.0);
  return 0;
}
