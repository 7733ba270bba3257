#include "metrics.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "vfreg/geometry/polyline.hpp"

namespace vfreg::robot::app {

TraceMetrics trace_metrics(const std::vector<RecordSample>& rows, double t_start,
                           const geometry::Points& curve, double trim_m) {
  TraceMetrics m;
  if (curve.rows() < 2) return m;
  // The plane that best fits the true curve (section 5): centroid and smallest principal axis.
  const Vec3 c = curve.colwise().mean().transpose();
  const Eigen::MatrixXd centred = curve.rowwise() - c.transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(centred.transpose() * centred);
  const Vec3 n = es.eigenvectors().col(0);
  auto project = [&](const Vec3& p) -> Vec3 { return p - n * n.dot(p - c); };
  geometry::Points flat(curve.rows(), 3);
  for (Eigen::Index i = 0; i < curve.rows(); ++i) flat.row(i) = project(curve.row(i).transpose()).transpose();
  const double length = geometry::arc_length(flat);
  double sum = 0.0;
  for (const RecordSample& r : rows) {
    if (r.time < t_start) continue;
    const geometry::PolylinePoint k = geometry::closest_point_on_polyline(flat, project(r.slave_p));
    if (!m.completed && k.arc_length >= length - 1e-3) {
      m.completed = true;
      m.completion_time_s = r.time - t_start;
    }
    if (m.completed) break;
    if (k.arc_length < trim_m || k.arc_length > length - trim_m) continue;
    sum += k.distance * k.distance;
    ++m.samples;
  }
  m.rms_mm = m.samples ? std::sqrt(sum / m.samples) * 1e3 : 0.0;
  return m;
}

MeanSd mean_sd(const std::vector<double>& v) {
  MeanSd r;
  if (v.empty()) return r;
  for (double x : v) r.mean += x;
  r.mean /= static_cast<double>(v.size());
  for (double x : v) r.sd += (x - r.mean) * (x - r.mean);
  r.sd = v.size() > 1 ? std::sqrt(r.sd / static_cast<double>(v.size() - 1)) : 0.0;
  return r;
}

}  // namespace vfreg::robot::app
