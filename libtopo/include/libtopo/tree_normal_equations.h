// Normal equations of rotations down a tree of segments, solved without a dense factorisation.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace topo {

// Solves normal · x = rhs for a root position (the first 3 unknowns) and a rotation a segment
// (3 unknowns each, in the order of `parent`, which has parents before children and -1 for the
// root): the normal equations of markers that move with their segment's ancestors alone, as
// FitSkeletonMotion's are. Such a matrix couples the root position with every rotation, and two
// rotations only where one segment is above the other. Eliminated from the leaves up, its block
// Cholesky factor keeps that pattern with no fill: each segment's 3x3 blocks with its ancestors
// and the root position, a few of them a segment, where a dense factorisation of all 3 + 3n
// unknowns took half of the motion fit's time (issue #14).
//
// One solver serves every solve over one tree: each segment's ancestors are listed once, here,
// and Solve allocates nothing (it runs a few times a frame; issue #14 asks the fits' inner loops
// to be allocation-free). Not safe to share between threads: each needs its own.
class TreeNormalEquations {
 public:
  explicit TreeNormalEquations(const std::vector<int>& parent);
  // Only the lower triangle of the diagonal blocks and the blocks in a segment's columns on its
  // ancestors' and the root position's rows are read. `normal` must be positive definite; those
  // blocks are overwritten by its factor L (normal = L Lᵀ, lower triangular in the order of
  // elimination), and `rhs` by the solution x.
  void Solve(Eigen::MatrixXd& normal, Eigen::VectorXd& rhs);

 private:
  // Segment k's unknowns eliminated after it, the ones it couples with: its ancestors, nearest
  // first, then the root position (-1).
  std::vector<std::vector<int>> above_;
  // L's diagonal blocks inverted, the root position's first.
  std::vector<Eigen::Matrix3d> inverse_;
};

}  // namespace topo
