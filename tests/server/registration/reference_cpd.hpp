#pragma once
// A deliberately plain CPD, written from Myronenko & Song (2010) Figs. 2–4 with the full M×N
// posterior matrix P stored and generic dense solves: the known answer the engine is checked
// against on small sets. Same joint normalization and σ² initialisation as the engine.

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "vfreg/geometry/transform.hpp"

namespace vfreg::reference {

using Mat = Eigen::MatrixXd;
using Vec = Eigen::VectorXd;

struct Posterior {
  Mat P;  // M × N
  double log_denominators = 0.0;
};

// P_mn = exp(−|x_n − y_m|²/2σ²) / (Σ_k exp(−|x_n − y_k|²/2σ²) + (2πσ²)^{3/2}·w/(1−w)·M/N).
inline Posterior posterior(const Mat& X, const Mat& TY, double sigma2, double w,
                           const Vec* a = nullptr) {
  const auto M = TY.rows(), N = X.rows();
  Posterior out{Mat(M, N), 0.0};
  const double c =
      w > 0 ? std::pow(2 * std::numbers::pi * sigma2, 1.5) * w / (1 - w) * double(M) / double(N)
            : 0.0;
  for (Eigen::Index n = 0; n < N; ++n) {
    double den = 0;
    for (Eigen::Index m = 0; m < M; ++m) {
      out.P(m, n) =
          (a ? (*a)[m] : 1.0) * std::exp(-(X.row(n) - TY.row(m)).squaredNorm() / (2 * sigma2));
      den += out.P(m, n);
    }
    out.P.col(n) /= (den + c);
    out.log_denominators += std::log(den + c);
  }
  return out;
}

inline double initial_sigma2(const Mat& X, const Mat& Y) {
  double s = 0;
  for (Eigen::Index n = 0; n < X.rows(); ++n)
    for (Eigen::Index m = 0; m < Y.rows(); ++m) s += (X.row(n) - Y.row(m)).squaredNorm();
  return s / (3.0 * double(X.rows()) * double(Y.rows()));
}

struct Normalized {
  Eigen::Vector3d center;
  double scale;
  Mat X, Y;
};

inline Normalized normalize(const Mat& X, const Mat& Y) {
  Mat both(X.rows() + Y.rows(), 3);
  both << X, Y;
  Normalized n;
  n.center = both.colwise().mean().transpose();
  n.scale = std::sqrt((both.rowwise() - n.center.transpose()).rowwise().squaredNorm().mean());
  n.X = (X.rowwise() - n.center.transpose()) / n.scale;
  n.Y = (Y.rowwise() - n.center.transpose()) / n.scale;
  return n;
}

inline Mat denormalize(const Normalized& n, const Mat& T) {
  return (T * n.scale).rowwise() + n.center.transpose();
}

// Fig. 2, `iterations` EM rounds from T = Y; returns the moved Y in the caller's units.
inline Mat rigid(const Mat& X0, const Mat& Y0, double w, int iterations, bool scale) {
  const Normalized n = normalize(X0, Y0);
  const Mat &X = n.X, &Y = n.Y;
  double sigma2 = initial_sigma2(X, Y);
  Mat T = Y;
  for (int it = 0; it < iterations; ++it) {
    const Mat P = posterior(X, T, sigma2, w).P;
    const double Np = P.sum();
    const Eigen::Vector3d mx = X.transpose() * P.transpose() * Vec::Ones(Y.rows()) / Np;
    const Eigen::Vector3d my = Y.transpose() * P * Vec::Ones(X.rows()) / Np;
    const Mat Xh = X.rowwise() - mx.transpose(), Yh = Y.rowwise() - my.transpose();
    const Mat A = Xh.transpose() * P.transpose() * Yh;
    Eigen::JacobiSVD<Mat> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Mat C = Mat::Identity(3, 3);
    C(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant();
    const Mat R = svd.matrixU() * C * svd.matrixV().transpose();
    const Vec P1 = P * Vec::Ones(X.rows()), Pt1 = P.transpose() * Vec::Ones(Y.rows());
    const double yPy = (Yh.transpose() * P1.asDiagonal() * Yh).trace();
    const double xPx = (Xh.transpose() * Pt1.asDiagonal() * Xh).trace();
    const double s = scale ? (A.transpose() * R).trace() / yPy : 1.0;
    const Eigen::Vector3d t = mx - s * R * my;
    T = (s * Y * R.transpose()).rowwise() + t.transpose();
    sigma2 = (xPx - 2 * s * (A.transpose() * R).trace() + s * s * yPy) / (Np * 3);
  }
  return denormalize(n, T);
}

// Fig. 3.
inline Mat affine(const Mat& X0, const Mat& Y0, double w, int iterations) {
  const Normalized n = normalize(X0, Y0);
  const Mat &X = n.X, &Y = n.Y;
  double sigma2 = initial_sigma2(X, Y);
  Mat T = Y;
  for (int it = 0; it < iterations; ++it) {
    const Mat P = posterior(X, T, sigma2, w).P;
    const double Np = P.sum();
    const Vec P1 = P * Vec::Ones(X.rows()), Pt1 = P.transpose() * Vec::Ones(Y.rows());
    const Eigen::Vector3d mx = X.transpose() * Pt1 / Np, my = Y.transpose() * P1 / Np;
    const Mat Xh = X.rowwise() - mx.transpose(), Yh = Y.rowwise() - my.transpose();
    const Mat B =
        (Xh.transpose() * P.transpose() * Yh) * (Yh.transpose() * P1.asDiagonal() * Yh).inverse();
    const Eigen::Vector3d t = mx - B * my;
    T = (Y * B.transpose()).rowwise() + t.transpose();
    sigma2 = ((Xh.transpose() * Pt1.asDiagonal() * Xh).trace() -
              (Xh.transpose() * P.transpose() * Yh * B.transpose()).trace()) /
             (Np * 3);
  }
  return denormalize(n, T);
}

// Fig. 4 with a given kernel matrix function of the normalized Y: G W solved by a general LU of
// (G + λσ²·d(P1)⁻¹) W = d(P1)⁻¹·P·X − Y.
template <class KernelFn>
Mat nonrigid(const Mat& X0, const Mat& Y0, double w, double lambda, int iterations,
             KernelFn kernel) {
  const Normalized n = normalize(X0, Y0);
  const Mat &X = n.X, &Y = n.Y;
  const auto M = Y.rows();
  Mat G(M, M);
  for (Eigen::Index i = 0; i < M; ++i)
    for (Eigen::Index j = 0; j < M; ++j) G(i, j) = kernel((Y.row(i) - Y.row(j)).squaredNorm());
  double sigma2 = initial_sigma2(X, Y);
  Mat T = Y;
  for (int it = 0; it < iterations; ++it) {
    const Mat P = posterior(X, T, sigma2, w).P;
    const Vec P1 = P * Vec::Ones(X.rows()), Pt1 = P.transpose() * Vec::Ones(M);
    const double Np = P1.sum();
    const Mat A = G + lambda * sigma2 * Mat(P1.cwiseInverse().asDiagonal());
    const Mat W = A.fullPivLu().solve(Mat(P1.cwiseInverse().asDiagonal()) * P * X - Y);
    T = Y + G * W;
    sigma2 =
        ((X.transpose() * Pt1.asDiagonal() * X).trace() - 2 * (((P * X).transpose()) * T).trace() +
         (T.transpose() * P1.asDiagonal() * T).trace()) /
        (Np * 3);
  }
  return denormalize(n, T);
}

}  // namespace vfreg::reference
