// Work over every unordered pair of N items, spread over the machine's cores.
#pragma once

#include <utility>
#include <vector>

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

}  // namespace topo
