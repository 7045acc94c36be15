// The information a peak of a log-likelihood over poses gives: minus its Hessian by central
// differences, with the negative eigenvalues set to zero (a saddle or a ridge of the objective
// adds no information along it). The particles' proposal covariance (dpslam_filter_impl.h) and
// the local matcher's scan information (local_scan_matcher.cpp) both take it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace sar_slam::core {

/// `f` maps an offset (x, y, heading; in whatever frame the caller perturbs the pose in) to the
/// log-likelihood there; `h` holds the difference steps per axis.
template <typename F>
Eigen::Matrix3d ClippedInformation(const F& f, const Eigen::Vector3d& h) {
  const double f0 = f(Eigen::Vector3d::Zero());
  Eigen::Matrix3d curvature;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d ei = Eigen::Vector3d::Unit(i) * h(i);
    curvature(i, i) = -(f(ei) + f(-ei) - 2.0 * f0) / (h(i) * h(i));
    for (int j = 0; j < i; ++j) {
      const Eigen::Vector3d ej = Eigen::Vector3d::Unit(j) * h(j);
      const double mixed = f(ei + ej) - f(ei - ej) - f(ej - ei) + f(-ei - ej);
      curvature(i, j) = curvature(j, i) = -mixed / (4.0 * h(i) * h(j));
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(curvature);
  return eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace sar_slam::core
