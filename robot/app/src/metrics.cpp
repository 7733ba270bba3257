#include "metrics.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "vfreg/geometry/polyline.hpp"

namespace vfreg::robot::app {

CurveProjection::CurveProjection(const geometry::Points& curve) {
  c_ = curve.colwise().mean().transpose();
  const Eigen::MatrixXd centred = curve.rowwise() - c_.transpose();
  Eigen::SelfAdjointEigenSolver<Mat3> es(centred.transpose() * centred);
  n_ = es.eigenvectors().col(0);  // the smallest principal axis
  flat_.resize(curve.rows(), 3);
  for (Eigen::Index i = 0; i < curve.rows(); ++i) {
    const Vec3 p = curve.row(i).transpose();
    flat_.row(i) = (p - n_ * n_.dot(p - c_)).transpose();
  }
  length_ = geometry::arc_length(flat_);
}

geometry::PolylinePoint CurveProjection::closest(const Vec3& p) const {
  return geometry::closest_point_on_polyline(flat_, p - n_ * n_.dot(p - c_));
}

TraceMetrics trace_metrics(const std::vector<RecordSample>& rows, double t_start,
                           const CurveProjection& flat, double trim_m) {
  TraceMetrics m;
  const double end_zone = flat.end_zone(trim_m);
  double sum = 0.0;
  for (const RecordSample& r : rows) {
    if (r.time < t_start) continue;
    const geometry::PolylinePoint k = flat.closest(r.slave_p);
    if (k.arc_length >= end_zone) {
      m.completed = true;
      m.completion_time_s = r.time - t_start;
      break;
    }
    if (k.arc_length < trim_m) continue;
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
