#include "libtopo/tree_normal_equations.h"

#include <Eigen/Cholesky>

namespace topo {

Eigen::VectorXd SolveTreeNormalEquations(Eigen::MatrixXd& normal, Eigen::VectorXd rhs, const std::vector<int>& parent) {
  const int n = static_cast<int>(parent.size());
  const auto at = [](int i) { return 3 + 3 * i; };  // i = -1: the root position
  const auto block = [&](int i, int j) { return normal.block<3, 3>(at(i), at(j)); };
  // The unknowns segment k couples with that are eliminated after it: its ancestors, then the
  // root position.
  std::vector<int> above;
  const auto couple = [&](int k) {
    above.clear();
    for (int a = parent[k]; a >= 0; a = parent[a]) above.push_back(a);
    above.push_back(-1);
  };
  // L's diagonal blocks inverted, the root position's first.
  std::vector<Eigen::Matrix3d> inverse(static_cast<size_t>(n) + 1);
  for (int k = n - 1; k >= -1; --k) {
    const Eigen::Matrix3d l = block(k, k).llt().matrixL();
    block(k, k) = l;
    inverse[k + 1] = l.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
    if (k < 0) break;
    couple(k);
    for (const int m : above) block(m, k) = (block(m, k) * inverse[k + 1].transpose()).eval();  // L_mk
    // The Schur complement: N_ab -= L_ak L_bkᵀ over the pairs of what k couples with, all of
    // which are coupled already (ancestors of one segment), so nothing fills in. Only the
    // blocks whose row is eliminated after their column are read, so only they are kept.
    for (size_t a = 0; a < above.size(); ++a) {
      for (size_t b = 0; b <= a; ++b) block(above[a], above[b]) -= block(above[a], k) * block(above[b], k).transpose();
    }
  }
  // L y = rhs in the order of elimination, then Lᵀ x = y in the reverse.
  for (int k = n - 1; k >= -1; --k) {
    const Eigen::Vector3d y = inverse[k + 1] * rhs.segment<3>(at(k));
    rhs.segment<3>(at(k)) = y;
    if (k < 0) break;
    couple(k);
    for (const int m : above) rhs.segment<3>(at(m)) -= block(m, k) * y;
  }
  for (int k = -1; k < n; ++k) {
    Eigen::Vector3d y = rhs.segment<3>(at(k));
    if (k >= 0) {
      couple(k);
      for (const int m : above) y -= block(m, k).transpose() * rhs.segment<3>(at(m));
    }
    rhs.segment<3>(at(k)) = inverse[k + 1].transpose() * y;
  }
  return rhs;
}

}  // namespace topo
