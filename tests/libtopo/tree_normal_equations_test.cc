// The tree-ordered block Cholesky of FitSkeletonMotion's normal equations
// (TreeNormalEquations), against a dense factorisation of the same matrix.
#include "libtopo/tree_normal_equations.h"

#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace {

bool Above(const std::vector<int>& parent, int a, int b) {  // a is b or one of b's ancestors
  for (int k = b; k >= 0; k = parent[k]) {
    if (k == a) return true;
  }
  return false;
}

// Normal equations JᵀJ + δI of markers that move with their segment and its ancestors: each
// marker's rows hold I for the root position and a random 3x3 block for each rotation above it,
// as FitSkeletonMotion's Jacobian does. Some segments have no markers, so only the damping holds
// their rotation where no descendant has any either.
Eigen::MatrixXd TreeNormal(const std::vector<int>& parent, std::mt19937& rng) {
  const int n = static_cast<int>(parent.size());
  std::normal_distribution<double> gauss;
  std::uniform_int_distribution<int> markers(0, 3);
  Eigen::MatrixXd normal = 1e-3 * Eigen::MatrixXd::Identity(3 + 3 * n, 3 + 3 * n);
  for (int i = 0; i < n; ++i) {
    for (int m = markers(rng); m > 0; --m) {
      Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(3, 3 + 3 * n);
      jacobian.leftCols<3>().setIdentity();
      for (int a = i; a >= 0; a = parent[a]) {
        jacobian.block<3, 3>(0, 3 + 3 * a) = Eigen::Matrix3d::NullaryExpr([&] { return 100.0 * gauss(rng); });
      }
      normal += jacobian.transpose() * jacobian;
    }
  }
  return normal;
}

// The same solution as a dense LDLT's, on random trees of 1-20 segments, chains and stars among
// them, reading only the pattern's lower side (NaN elsewhere changes nothing).
TEST(TreeNormalEquations, SolvesAsADenseFactorisationDoes) {
  int solved = 0;
  for (unsigned seed = 1; seed <= 60; ++seed) {
    std::mt19937 rng(seed);
    const int n = 1 + static_cast<int>(seed % 20);
    std::vector<int> parent(n, -1);
    for (int k = 1; k < n; ++k) {
      parent[k] = seed % 3 == 0 ? k - 1 : seed % 3 == 1 ? 0 : std::uniform_int_distribution<int>(0, k - 1)(rng);
    }
    const Eigen::MatrixXd normal = TreeNormal(parent, rng);
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(3 + 3 * n);
    const Eigen::VectorXd dense = normal.ldlt().solve(rhs);
    // NaN where the pattern has zeros, and on the upper side of it.
    Eigen::MatrixXd pattern = normal;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (int a = 0; a < n; ++a) {
      pattern.block<3, 3>(3 + 3 * a, 0).setConstant(nan);
      pattern.block<3, 3>(3 + 3 * a, 3 + 3 * a).triangularView<Eigen::StrictlyUpper>().setConstant(nan);
      for (int b = 0; b < n; ++b) {
        if (a != b && Above(parent, b, a)) pattern.block<3, 3>(3 + 3 * a, 3 + 3 * b).setConstant(nan);
        if (Above(parent, a, b) || Above(parent, b, a)) continue;
        ASSERT_EQ((normal.block<3, 3>(3 + 3 * a, 3 + 3 * b).norm()), 0.0) << "seed " << seed;
        pattern.block<3, 3>(3 + 3 * a, 3 + 3 * b).setConstant(nan);
      }
    }
    pattern.topLeftCorner<3, 3>().triangularView<Eigen::StrictlyUpper>().setConstant(nan);
    Eigen::VectorXd tree = rhs;
    topo::TreeNormalEquations(parent).Solve(pattern, tree);
    ASSERT_TRUE(tree.allFinite()) << "seed " << seed;
    // Backward stable, as Cholesky is: the residual is rounding's of the matrix times the
    // solution. The damping alone holds the rotations of segments without markers below, so the
    // matrix is ill-conditioned and the two solutions agree to its condition times rounding.
    EXPECT_LT((normal * tree - rhs).norm(), 1e-14 * (normal.norm() * tree.norm() + rhs.norm())) << "seed " << seed;
    const Eigen::VectorXd singular = normal.jacobiSvd().singularValues();
    const double condition = singular(0) / singular(singular.size() - 1);
    EXPECT_LT((tree - dense).norm(), 1e-14 * condition * dense.norm())
        << "seed " << seed << ", " << n << " segments, condition " << condition;
    solved += (tree - dense).norm() < 1e-14 * condition * dense.norm();
  }
  EXPECT_EQ(solved, 60);
}

// One solver serves many systems over its tree: each solve is a fresh solver's, to the bit.
TEST(TreeNormalEquations, OneSolverSolvesEachSystemAsAFreshOne) {
  std::mt19937 rng(11);
  const std::vector<int> parent = {-1, 0, 1, 2, 0, 4, 0};
  topo::TreeNormalEquations reused(parent);
  for (int system = 0; system < 5; ++system) {
    const Eigen::MatrixXd normal = TreeNormal(parent, rng);
    const Eigen::VectorXd rhs = Eigen::VectorXd::Random(normal.rows());
    Eigen::MatrixXd a = normal, b = normal;
    Eigen::VectorXd x = rhs, y = rhs;
    reused.Solve(a, x);
    topo::TreeNormalEquations(parent).Solve(b, y);
    EXPECT_EQ(x, y) << "system " << system;
    EXPECT_LT((normal * x - rhs).norm(), 1e-14 * (normal.norm() * x.norm() + rhs.norm())) << "system " << system;
  }
}

// The factor it leaves is L with normal = L Lᵀ, on the blocks of the pattern.
TEST(TreeNormalEquations, LeavesTheCholeskyFactor) {
  std::mt19937 rng(7);
  const std::vector<int> parent = {-1, 0, 1, 1, 0, 4};
  const Eigen::MatrixXd normal = TreeNormal(parent, rng);
  Eigen::MatrixXd factor = normal;
  Eigen::VectorXd x = Eigen::VectorXd::Ones(normal.rows());
  topo::TreeNormalEquations(parent).Solve(factor, x);
  // The pattern's lower blocks, in the order of elimination: a segment's blocks with what is
  // eliminated after it (its ancestors, then the root position, which comes last).
  const std::vector<int> order = {5, 4, 3, 2, 1, 0, -1};
  Eigen::MatrixXd l = Eigen::MatrixXd::Zero(normal.rows(), normal.cols());
  const auto at = [](int i) { return 3 + 3 * i; };
  for (const int k : order) {
    l.block<3, 3>(at(k), at(k)) = factor.block<3, 3>(at(k), at(k)).triangularView<Eigen::Lower>().toDenseMatrix();
    if (k < 0) continue;
    std::vector<int> after = {-1};
    for (int a = parent[k]; a >= 0; a = parent[a]) after.push_back(a);
    for (const int m : after) l.block<3, 3>(at(m), at(k)) = factor.block<3, 3>(at(m), at(k));
  }
  // Permuted to the order of elimination, L is lower triangular and L Lᵀ is the matrix.
  Eigen::PermutationMatrix<Eigen::Dynamic> perm(normal.rows());
  for (size_t p = 0; p < order.size(); ++p) {
    for (int c = 0; c < 3; ++c) perm.indices()[at(order[p]) + c] = static_cast<int>(3 * p) + c;
  }
  const Eigen::MatrixXd permuted = perm * l * perm.transpose();
  EXPECT_EQ(permuted.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().norm(), 0.0);
  EXPECT_LT((l * l.transpose() - normal).norm(), 1e-9 * normal.norm());
}

}  // namespace
