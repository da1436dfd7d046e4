// The rotation nearest a 3x3 matrix: what a sum of rotations averages to.
#pragma once

#include <Eigen/Core>
#include <Eigen/SVD>

namespace topo {

// The rotation nearest (Frobenius) to `sum`, from its SVD with the reflection taken out: for a
// sum of rotations, their chordal mean.
inline Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& sum) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace topo
