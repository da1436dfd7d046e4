#include "libtopo/tree_normal_equations.h"

#include <Eigen/Cholesky>

namespace topo {
namespace {

int At(int i) { return 3 + 3 * i; }  // i = -1: the root position

}  // namespace

TreeNormalEquations::TreeNormalEquations(const std::vector<int>& parent)
    : above_(parent.size()), inverse_(parent.size() + 1) {
  for (size_t k = 0; k < parent.size(); ++k) {
    for (int a = parent[k]; a >= 0; a = parent[a]) above_[k].push_back(a);
    above_[k].push_back(-1);
  }
}

void TreeNormalEquations::Solve(Eigen::MatrixXd& normal, Eigen::VectorXd& rhs) {
  const int n = static_cast<int>(above_.size());
  const auto block = [&](int i, int j) { return normal.block<3, 3>(At(i), At(j)); };
  for (int k = n - 1; k >= -1; --k) {
    const Eigen::Matrix3d l = block(k, k).llt().matrixL();
    block(k, k) = l;
    inverse_[k + 1] = l.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
    if (k < 0) break;
    const std::vector<int>& above = above_[k];
    for (const int m : above) block(m, k) = (block(m, k) * inverse_[k + 1].transpose()).eval();  // L_mk
    // The Schur complement: N_ab -= L_ak L_bkᵀ over the pairs of what k couples with, all of
    // which are coupled already (ancestors of one segment), so nothing fills in. Only the
    // blocks whose row is eliminated after their column are read, so only they are kept.
    for (size_t a = 0; a < above.size(); ++a) {
      for (size_t b = 0; b <= a; ++b) block(above[a], above[b]) -= block(above[a], k) * block(above[b], k).transpose();
    }
  }
  // L y = rhs in the order of elimination, then Lᵀ x = y in the reverse.
  for (int k = n - 1; k >= -1; --k) {
    const Eigen::Vector3d y = inverse_[k + 1] * rhs.segment<3>(At(k));
    rhs.segment<3>(At(k)) = y;
    if (k < 0) break;
    for (const int m : above_[k]) rhs.segment<3>(At(m)) -= block(m, k) * y;
  }
  for (int k = -1; k < n; ++k) {
    Eigen::Vector3d y = rhs.segment<3>(At(k));
    if (k >= 0) {
      for (const int m : above_[k]) y -= block(m, k).transpose() * rhs.segment<3>(At(m));
    }
    rhs.segment<3>(At(k)) = inverse_[k + 1].transpose() * y;
  }
}

}  // namespace topo
