// Work over every unordered pair of N items, spread over the machine's cores.
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include <Eigen/Core>

namespace topo {

// Calls f(i, j) once for every 0 <= i < j < n, in parallel (OpenMP); f must be safe to call
// concurrently for different pairs.
template <typename F>
void ForEachPairInParallel(int n, F&& f) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) pairs.emplace_back(i, j);
  }
#pragma omp parallel for schedule(dynamic)
  for (size_t p = 0; p < pairs.size(); ++p) f(pairs[p].first, pairs[p].second);
}

// Pairs left NaN (too few common frames to weigh) get the matrix's lowest weight (or 0, when
// that is lower) minus 1, so that a spanning tree takes them only when nothing else connects.
inline void RankUnweighedPairsLowest(Eigen::MatrixXd& weights) {
  double lowest = 0.0;
  for (const double w : weights.reshaped()) {
    if (!std::isnan(w)) lowest = std::min(lowest, w);
  }
  for (double& w : weights.reshaped()) {
    if (std::isnan(w)) w = lowest - 1.0;
  }
}

}  // namespace topo
