#include "pipeline/segments_from_motion.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include <Eigen/Eigenvalues>

#include "libtopo/marker_jumps.h"
#include "libtopo/order_statistics.h"
#include "pipeline/skeleton_solve.h"
#include "pipeline/two_body_test.h"

namespace pipeline {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Noise-free data have spreads of rounding error: no marker's floor is taken below this.
constexpr double kMinFloorMm = 0.01;
// A marker's floor is its third-smallest spread: on a segment of 4 markers, its farthest rigid
// partner. The second-smallest is too often a marker beside it on a neighbour whose skin moves
// little; measured on 01_01.c3d against cmu41 (adjusted Rand index 0.62 with the second, 0.81 with
// the third, at rigidity 1.3), and no worse on the virtual markers.
constexpr size_t kFloorRank = 3;

using Group = std::vector<size_t>;

// A group's labels, "A, B, C", for messages.
std::string GroupLabels(const Group& g, const std::vector<std::string>& labels) {
  std::string text;
  for (size_t k = 0; k < g.size(); ++k) text += (k ? ", " : "") + labels[g[k]];
  return text;
}
// A recording's point that is not used: a second point of a label it already has.
constexpr size_t kUnused = std::numeric_limits<size_t>::max();


// A capture's glitches (topo::JumpCounts: spikes, ghosts, label swaps) make a marker leap
// farther in one frame than it moves. One spike in 600 frames made every spread of its marker
// 40 m; one swap of 6 frames left a whole segment out.

// A pair's distance can jump where neither marker leaps past its own bound: a marker at the end
// of a fast limb steps far from frame to frame, while the distance to its rigid partners barely
// steps. A jump of the distance: kPairJumpSteps times its mean step, and at least kPairJumpMinMm.
constexpr double kPairJumpSteps = 20.0, kPairJumpMinMm = 5.0;
// Between jumps a pair's distance runs in pieces. The longest piece is the pair as it is; a piece
// whose mean distance is more than kLevelSteps of the pair's mean steps (and kLevelMinMm) from
// the longest's is a glitch while it lasts and is left out (topo::GlitchPieces: unless such
// pieces would be more than a quarter of the pair's frames).
constexpr double kLevelSteps = 3.0, kLevelMinMm = 1.0;

inline double Squared(double x) { return x * x; }

// jumps[f * points + p]: how many of marker p's samples up to frame f are jumps.
std::vector<std::uint32_t> MarkerJumps(const mocap::MarkerRecording& rec) {
  const size_t points = rec.NumPoints(), frames = rec.NumFrames();
  std::vector<std::uint32_t> jumps(points * frames, 0);
  std::vector<Eigen::Vector3d> track(frames);
  std::vector<std::uint32_t> own;
  for (size_t p = 0; p < points; ++p) {
    for (size_t f = 0; f < frames; ++f) track[f] = Eigen::Vector3d(rec.At(f, p, 0), rec.At(f, p, 1), rec.At(f, p, 2));
    topo::JumpCounts(frames, [&](size_t f) { return rec.Present(f, p) ? &track[f] : nullptr; }, own);
    for (size_t f = 0; f < frames; ++f) jumps[f * points + p] = own[f];
  }
  return jumps;
}

// The two passes PairSpreads makes over a recording's pairs.
enum class Pass {
  kSteps,   // each pair's mean step from frame to frame within pieces
  kPieces,  // its pieces between jumps, each piece's distances summed
};

// A piece of a pair's distance: its frames, and their distances summed about the piece's first
// one, so that the variance keeps its digits whatever the glitch's distance is.
struct Piece {
  double origin = 0.0, sum = 0.0, sum_sq = 0.0;
  size_t frames = 0;
  double Mean() const { return origin + sum / static_cast<double>(frames); }
  // The sum of squared deviations from the mean.
  double Deviations() const { return std::max(0.0, sum_sq - sum * sum / static_cast<double>(frames)); }
};

// The frames, mean and sum of squared deviations of a pair's kept pieces, merged piece by piece
// (Chan, Golub & LeVeque's pairwise update).
struct Moments {
  size_t frames = 0;
  double mean = 0.0, deviations = 0.0;
  void Add(const Piece& piece) {
    if (piece.frames == 0) return;
    const double n = static_cast<double>(frames), m = static_cast<double>(piece.frames);
    const double delta = piece.Mean() - mean;
    mean += delta * m / (n + m);
    deviations += piece.Deviations() + delta * delta * n * m / (n + m);
    frames += piece.frames;
  }
};

// Adds each pair's pieces but its glitches (kLevelSteps above) to its moments; empties `pieces`.
void AddKeptPieces(const std::vector<double>& step_sum, const std::vector<size_t>& steps,
                   std::vector<std::vector<Piece>>& pieces, std::vector<Moments>& moments) {
  std::vector<char> glitch;
  for (size_t k = 0; k < pieces.size(); ++k) {
    if (pieces[k].empty()) continue;
    const double tolerance =
        std::max(kLevelMinMm, kLevelSteps * step_sum[k] / std::max(1.0, static_cast<double>(steps[k])));
    topo::GlitchPieces(pieces[k], [&](double mean, double level) { return std::abs(mean - level) > tolerance; }, glitch);
    for (size_t c = 0; c < pieces[k].size(); ++c) {
      if (!glitch[c]) moments[k].Add(pieces[k][c]);
    }
    pieces[k].clear();
  }
}

// Each pair's spread: the standard deviation of its distance over the frames both are seen in
// (glitches left out: the pieces above), all recordings pooled (the markers stay put on the body
// through a session).
class PairSpreads {
 public:
  PairSpreads(const std::vector<const mocap::MarkerRecording*>& recordings, const std::vector<std::vector<size_t>>& index,
              size_t markers, size_t min_common)
      : n_(markers), spread_(n_ * n_, kNaN), seen_(n_, 0) {
    std::vector<Moments> moments(n_ * n_);
    // Each recording's pairs as the passes go: the last distance and its frame, the piece and
    // the pair's own jumps so far, and the mean step's sums.
    std::vector<double> last(n_ * n_, 0.0), step_sum(n_ * n_, 0.0);
    std::vector<std::ptrdiff_t> last_frame(n_ * n_, -1);
    std::vector<std::uint32_t> piece(n_ * n_, 0), pair_jumps(n_ * n_, 0);
    std::vector<size_t> steps(n_ * n_, 0);
    std::vector<std::vector<Piece>> pieces(n_ * n_);
    for (size_t r = 0; r < recordings.size(); ++r) {
      const mocap::MarkerRecording& rec = *recordings[r];
      const std::vector<size_t>& global = index[r];
      const size_t points = rec.NumPoints();
      const auto frames = static_cast<std::ptrdiff_t>(rec.NumFrames());
      const std::vector<std::uint32_t> jumps = MarkerJumps(rec);
      for (size_t p = 0; p < points; ++p) {
        if (global[p] == kUnused) continue;
        for (std::ptrdiff_t f = 0; f < frames; ++f) seen_[global[p]] += rec.Present(static_cast<size_t>(f), p);
      }
      for (const Pass pass : {Pass::kSteps, Pass::kPieces}) {
        std::fill(last_frame.begin(), last_frame.end(), -1);
        std::fill(piece.begin(), piece.end(), 0);
        std::fill(pair_jumps.begin(), pair_jumps.end(), 0);
#pragma omp parallel for schedule(dynamic)
        for (std::ptrdiff_t pi = 0; pi < static_cast<std::ptrdiff_t>(points); ++pi) {
          const auto p = static_cast<size_t>(pi);
          if (global[p] == kUnused) continue;
          for (std::ptrdiff_t fi = 0; fi < frames; ++fi) {
            const auto f = static_cast<size_t>(fi);
            if (!rec.Present(f, p)) continue;
            const double a[3] = {rec.At(f, p, 0), rec.At(f, p, 1), rec.At(f, p, 2)};
            for (size_t q = 0; q < points; ++q) {
              if (global[q] == kUnused || global[q] <= global[p] || !rec.Present(f, q)) continue;
              const double d = std::sqrt(Squared(a[0] - rec.At(f, q, 0)) + Squared(a[1] - rec.At(f, q, 1)) +
                                         Squared(a[2] - rec.At(f, q, 2)));
              const size_t k = global[p] * n_ + global[q];
              const bool near = last_frame[k] >= 0 && static_cast<size_t>(fi - last_frame[k]) <= topo::JumpOptions{}.reach;
              const double step = near ? d - last[k] : 0.0;
              last[k] = d;
              last_frame[k] = fi;
              // A new piece where either marker jumped since the pair's last common frame, or
              // (after the first pass) their distance did.
              const std::uint32_t marker_jumps = jumps[f * points + p] + jumps[f * points + q];
              if (pass == Pass::kSteps) {
                if (near && marker_jumps == piece[k]) step_sum[k] += std::abs(step), ++steps[k];
                piece[k] = marker_jumps;
                continue;
              }
              const double mean_step = step_sum[k] / std::max(1.0, static_cast<double>(steps[k]));
              if (near && std::abs(step) > std::max(kPairJumpMinMm, kPairJumpSteps * mean_step)) ++pair_jumps[k];
              piece[k] = marker_jumps + pair_jumps[k];
              if (pieces[k].size() <= piece[k]) pieces[k].resize(piece[k] + 1);
              Piece& current = pieces[k][piece[k]];
              if (current.frames == 0) current.origin = d;
              current.sum += d - current.origin;
              current.sum_sq += (d - current.origin) * (d - current.origin);
              ++current.frames;
            }
          }
        }
        if (pass == Pass::kPieces) AddKeptPieces(step_sum, steps, pieces, moments);
      }
      std::fill(step_sum.begin(), step_sum.end(), 0.0);
      std::fill(steps.begin(), steps.end(), 0);
    }
    for (size_t i = 0; i < n_; ++i) {
      for (size_t j = i + 1; j < n_; ++j) {
        const size_t k = i * n_ + j;
        if (moments[k].frames < std::max<size_t>(min_common, 2)) continue;
        spread_[k] = spread_[j * n_ + i] = std::sqrt(moments[k].deviations / static_cast<double>(moments[k].frames));
      }
    }
    floor_.assign(n_, 0.0);
    for (size_t i = 0; i < n_; ++i) {
      std::vector<double> own;
      for (size_t j = 0; j < n_; ++j) {
        if (j != i && !std::isnan(spread_[i * n_ + j])) own.push_back(spread_[i * n_ + j]);
      }
      if (own.size() < 2) continue;
      floor_[i] = std::max(kMinFloorMm, topo::SelectKth(own, std::min<size_t>(kFloorRank, own.size()) - 1));
    }
  }

  // NaN: the pair was not seen together often enough.
  double operator()(size_t i, size_t j) const { return spread_[i * n_ + j]; }
  size_t Seen(size_t i) const { return seen_[i]; }
  // What a marker's rigid partners show: its kFloorRank-th smallest spread to another marker, at
  // least kMinFloorMm; 0 with fewer than two known.
  double Floor(size_t i) const { return floor_[i]; }
  // Each spread divided by its pair's rms floor, sqrt((floor_i² + floor_j²) / 2): markers differ in
  // noise (skin over muscle slides more than over bone), so each pair is judged by its own.
  void Normalise() {
    for (size_t i = 0; i < n_; ++i) {
      for (size_t j = 0; j < n_; ++j) {
        if (i != j) spread_[i * n_ + j] /= std::sqrt(0.5 * (floor_[i] * floor_[i] + floor_[j] * floor_[j]));
      }
    }
  }
  size_t Size() const { return n_; }

  // The 90th percentile of the spreads of the pairs within `g` (0 with none known).
  double Percentile90(const Group& g) const {
    std::vector<double> values;
    for (size_t a = 0; a < g.size(); ++a) {
      for (size_t b = a + 1; b < g.size(); ++b) {
        if (const double s = (*this)(g[a], g[b]); !std::isnan(s)) values.push_back(s);
      }
    }
    if (values.empty()) return 0.0;
    return topo::SelectKth(values, std::min(values.size() - 1, static_cast<size_t>(0.9 * static_cast<double>(values.size()))));
  }

 private:
  size_t n_;
  std::vector<double> spread_, floor_;
  std::vector<size_t> seen_;
};

// The affinity of the markers of `g`: exp(-spread² / 2 threshold²), 0 for pairs never seen together.
Eigen::MatrixXd Affinity(const PairSpreads& spreads, const Group& g, double threshold) {
  const auto n = static_cast<Eigen::Index>(g.size());
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index a = 0; a < n; ++a) {
    for (Eigen::Index b = a + 1; b < n; ++b) {
      const double s = spreads(g[static_cast<size_t>(a)], g[static_cast<size_t>(b)]);
      if (!std::isnan(s)) w(a, b) = w(b, a) = std::exp(-0.5 * (s / threshold) * (s / threshold));
    }
  }
  return w;
}

// 1 / sqrt(degree), 0 for a node with no links.
Eigen::VectorXd InverseRoot(const Eigen::VectorXd& degree) {
  Eigen::VectorXd inv_sqrt(degree.size());
  for (Eigen::Index a = 0; a < degree.size(); ++a) inv_sqrt(a) = degree(a) > 0.0 ? 1.0 / std::sqrt(degree(a)) : 0.0;
  return inv_sqrt;
}

// The normalised Laplacian I - D^-1/2 W D^-1/2 of affinity `w`, given D^-1/2.
Eigen::MatrixXd NormalisedLaplacian(const Eigen::MatrixXd& w, const Eigen::VectorXd& inv_sqrt) {
  return Eigen::MatrixXd::Identity(w.rows(), w.cols()) - inv_sqrt.asDiagonal() * w * inv_sqrt.asDiagonal();
}

// Splits `g` in two: apart along its affinity graph's components when it has several, else at
// the normalised cut (Shi & Malik) along the Fiedler vector of the normalised Laplacian.
std::pair<Group, Group> Bisect(const PairSpreads& spreads, const Group& g, double threshold) {
  const Eigen::MatrixXd w = Affinity(spreads, g, threshold);
  const auto n = w.rows();
  std::vector<int> component(static_cast<size_t>(n), -1);
  std::vector<Eigen::Index> stack{0};
  component[0] = 0;
  while (!stack.empty()) {
    const Eigen::Index a = stack.back();
    stack.pop_back();
    for (Eigen::Index b = 0; b < n; ++b) {
      if (w(a, b) > 0.0 && component[static_cast<size_t>(b)] < 0) {
        component[static_cast<size_t>(b)] = 0;
        stack.push_back(b);
      }
    }
  }
  Group first, second;
  if (std::count(component.begin(), component.end(), 0) < n) {
    for (Eigen::Index a = 0; a < n; ++a) (component[static_cast<size_t>(a)] == 0 ? first : second).push_back(g[static_cast<size_t>(a)]);
    return {first, second};
  }
  const Eigen::VectorXd degree = w.rowwise().sum();
  const Eigen::VectorXd inv_sqrt = InverseRoot(degree);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(NormalisedLaplacian(w, inv_sqrt));
  const Eigen::VectorXd fiedler = inv_sqrt.cwiseProduct(eigen.eigenvectors().col(1));
  std::vector<Eigen::Index> order(static_cast<size_t>(n));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return fiedler(a) < fiedler(b); });
  // Sweep the cut along the order: moving a node to the first side adds its links to the second
  // side to the cut and takes away those to the first.
  std::vector<bool> in_first(static_cast<size_t>(n), false);
  const double volume = degree.sum();
  double cut = 0.0, first_volume = 0.0, best = std::numeric_limits<double>::infinity();
  Eigen::Index best_k = 1;
  for (Eigen::Index k = 0; k + 1 < n; ++k) {
    const Eigen::Index a = order[static_cast<size_t>(k)];
    for (Eigen::Index b = 0; b < n; ++b) {
      if (b != a) cut += in_first[static_cast<size_t>(b)] ? -w(a, b) : w(a, b);
    }
    in_first[static_cast<size_t>(a)] = true;
    first_volume += degree(a);
    const double ncut = cut / first_volume + cut / (volume - first_volume);
    if (ncut < best) {
      best = ncut;
      best_k = k + 1;
    }
  }
  for (Eigen::Index k = 0; k < n; ++k) (k < best_k ? first : second).push_back(g[static_cast<size_t>(order[static_cast<size_t>(k)])]);
  std::sort(first.begin(), first.end());
  std::sort(second.begin(), second.end());
  return {first, second};
}

// The eigengap's count: the k with the largest gap between the k-th and (k+1)-th smallest
// eigenvalues of the normalised Laplacian, k up to half the markers.
size_t EigengapCount(const PairSpreads& spreads, const Group& markers, double threshold) {
  if (markers.size() < 3) return markers.size();
  const Eigen::MatrixXd w = Affinity(spreads, markers, threshold);
  const auto n = w.rows();
  const Eigen::MatrixXd laplacian = NormalisedLaplacian(w, InverseRoot(w.rowwise().sum()));
  const Eigen::VectorXd lambda = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(laplacian, Eigen::EigenvaluesOnly).eigenvalues();
  size_t best = 1;
  double gap = -1.0;
  for (Eigen::Index k = 1; k <= n / 2; ++k) {
    if (lambda(k) - lambda(k - 1) > gap) {
      gap = lambda(k) - lambda(k - 1);
      best = static_cast<size_t>(k);
    }
  }
  return best;
}

// How clearly the motion parts each segment (the groups of min_markers or more, in `map`'s
// order) from its nearest, the one whose union with it is most nearly rigid by the spreads: by
// rigid fits, which pool every marker's evidence. The least clear of those pairs.
FoundSegments::Parting WeakestParting(const std::vector<const mocap::MarkerRecording*>& recordings,
                                      const std::vector<std::string>& labels, const PairSpreads& spreads,
                                      const std::vector<Group>& groups, const mocap::SegmentMap& map,
                                      size_t min_markers) {
  std::vector<Group> kept;
  for (const Group& g : groups) {
    if (g.size() >= min_markers) kept.push_back(g);
  }
  const std::vector<std::vector<size_t>> point_of = PointsOfMarkers(recordings, labels);
  FoundSegments::Parting weakest;
  std::set<std::pair<size_t, size_t>> tested;
  for (size_t a = 0; a < kept.size(); ++a) {
    double nearest = std::numeric_limits<double>::infinity();
    size_t b_nearest = a;
    for (size_t b = 0; b < kept.size(); ++b) {
      if (b == a) continue;
      Group u = kept[a];
      u.insert(u.end(), kept[b].begin(), kept[b].end());
      if (const double s = spreads.Percentile90(u); s < nearest) {
        nearest = s;
        b_nearest = b;
      }
    }
    if (b_nearest == a || !tested.insert({std::min(a, b_nearest), std::max(a, b_nearest)}).second) continue;
    const auto test = TestTwoBodies(recordings, point_of, kept[a], kept[b_nearest]);
    if (test && !(test->z >= weakest.z)) weakest = {map.segments[a].name, map.segments[b_nearest].name, test->z};
  }
  return weakest;
}

}  // namespace

std::string SegmentFindingOptions::Validate() const {
  if (min_markers < 1) return "min_markers must be at least 1";
  if (segments_count == 1) return "segments_count must be 0 (from the data) or at least 2";
  if (!(rigidity > 0.0)) return "rigidity must be positive";
  if (!(rigidity_mm >= 0.0)) return "rigidity_mm must be 0 (from the noise floor) or positive";
  if (threads < 0) return "threads must be 0 or positive";
  return "";
}

FoundSegments FindSegments(const std::vector<const mocap::MarkerRecording*>& recordings,
                           const SegmentFindingOptions& options) {
  using Kind = SolveError::Kind;
  if (const std::string fault = options.Validate(); !fault.empty()) throw SolveError(Kind::kBadInput, fault);
  if (recordings.empty()) throw SolveError(Kind::kBadInput, "no recording to find segments in");
  if (options.threads > 0) omp_set_num_threads(options.threads);
  // The markers by label, in the order the recordings first give them.
  std::vector<std::string> labels;
  std::map<std::string, size_t> by_label;
  std::vector<std::vector<size_t>> index;
  for (const mocap::MarkerRecording* rec : recordings) {
    if (rec->dims != 3) throw SolveError(Kind::kBadInput, "segments are found from 3-D markers; these are 2-D points");
    index.emplace_back();
    for (const std::string& label : rec->labels) {
      const auto [it, added] = by_label.emplace(label, labels.size());
      if (added) labels.push_back(label);
      const bool again = std::find(index.back().begin(), index.back().end(), it->second) != index.back().end();
      index.back().push_back(again ? kUnused : it->second);
    }
  }
  FoundSegments found;
  for (const mocap::MarkerRecording* rec : recordings) found.frames += rec->NumFrames();
  PairSpreads spreads(recordings, index, labels.size(), options.min_common_frames);

  Group markers;  // those with a floor: two spreads or more known
  for (size_t i = 0; i < labels.size(); ++i) {
    if (spreads.Floor(i) > 0.0) markers.push_back(i);
  }
  if (markers.size() < 2) {
    throw SolveError(Kind::kTooLittleMotion,
                     "no two markers are seen together in " + std::to_string(options.min_common_frames) +
                         " frames or more: there is no motion to find segments from");
  }
  std::vector<double> floors;
  for (size_t i : markers) floors.push_back(spreads.Floor(i));
  found.noise_floor_mm = topo::SelectUpperMedian(floors);
  // From here on, spreads are in noise floors (or stay in mm with a threshold in mm).
  if (options.rigidity_mm <= 0.0) spreads.Normalise();
  const double threshold = options.rigidity_mm > 0.0 ? options.rigidity_mm : options.rigidity;
  found.rigidity = threshold;
  const auto Spread = [&](double value) {
    std::ostringstream text;
    text.precision(3);
    text << value << (options.rigidity_mm > 0.0 ? " mm" : " noise floors");
    return text.str();
  };
  found.eigengap_segments = EigengapCount(spreads, markers, threshold);

  // Split the least rigid group until every group is rigid (or there are segments_count).
  std::vector<Group> groups{markers};
  const bool counted = options.segments_count > 0;
  while (!counted || groups.size() < options.segments_count) {
    size_t worst = groups.size();
    double worst_spread = counted ? -1.0 : threshold;
    for (size_t g = 0; g < groups.size(); ++g) {
      if (groups[g].size() < 2) continue;
      if (const double s = spreads.Percentile90(groups[g]); s > worst_spread) {
        worst_spread = s;
        worst = g;
      }
    }
    if (worst == groups.size()) break;
    auto [first, second] = Bisect(spreads, groups[worst], threshold);
    groups[worst] = std::move(first);
    groups.push_back(std::move(second));
  }
  // A split may part one body's markers at a joint of the cut's choosing: groups whose union is
  // rigid are merged again, the most rigid union first.
  while (!counted) {
    double best = std::numeric_limits<double>::infinity();
    size_t best_a = 0, best_b = 0;
    for (size_t a = 0; a < groups.size(); ++a) {
      for (size_t b = a + 1; b < groups.size(); ++b) {
        // Cheap test first: most pairs across must be within the threshold.
        size_t within = 0, known = 0;
        for (size_t i : groups[a]) {
          for (size_t j : groups[b]) {
            if (const double s = spreads(i, j); !std::isnan(s)) {
              ++known;
              within += s <= threshold;
            }
          }
        }
        if (known == 0 || 2 * within < known) continue;
        Group u = groups[a];
        u.insert(u.end(), groups[b].begin(), groups[b].end());
        if (const double s = spreads.Percentile90(u); s <= threshold && s < best) {
          best = s;
          best_a = a;
          best_b = b;
        }
      }
    }
    if (!std::isfinite(best)) break;
    groups[best_a].insert(groups[best_a].end(), groups[best_b].begin(), groups[best_b].end());
    std::sort(groups[best_a].begin(), groups[best_a].end());
    groups.erase(groups.begin() + static_cast<std::ptrdiff_t>(best_b));
  }

  std::stable_sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) {
    return a.size() != b.size() ? a.size() > b.size() : a.front() < b.front();
  });
  std::vector<bool> placed(labels.size(), false);
  for (const Group& g : groups) {
    if (g.size() >= options.min_markers) {
      mocap::SegmentMap::Segment segment{"S" + std::to_string(found.map.segments.size() + 1), {}};
      for (size_t i : g) {
        segment.labels.push_back(labels[i]);
        placed[i] = true;
      }
      found.map.segments.push_back(std::move(segment));
      found.spread.push_back(spreads.Percentile90(g));
    }
  }
  found.weakest_parting = WeakestParting(recordings, labels, spreads, groups, found.map, options.min_markers);
  for (const Group& g : groups) {
    if (g.size() >= options.min_markers) continue;
    for (size_t i : g) {
      std::string reason;
      if (g.size() == 1) {
        double nearest = std::numeric_limits<double>::infinity();
        for (size_t j : markers) {
          if (j != i && !std::isnan(spreads(i, j))) nearest = std::min(nearest, spreads(i, j));
        }
        reason = "keeps its distance to no other marker (its smallest spread is " + Spread(nearest) + ")";
      } else {
        reason = "on a rigid group of " + std::to_string(g.size()) + " markers (" + GroupLabels(g, labels) +
                 "), fewer than " + std::to_string(options.min_markers);
      }
      found.left_out.push_back({labels[i], reason});
    }
  }
  for (size_t i = 0; i < labels.size(); ++i) {
    if (std::find(markers.begin(), markers.end(), i) != markers.end()) continue;
    found.left_out.push_back({labels[i], spreads.Seen(i) == 0 ? "never seen"
                                                              : "seen with fewer than two other markers in " +
                                                                    std::to_string(options.min_common_frames) +
                                                                    " frames or more"});
  }
  if (found.map.segments.size() < 2) {
    double largest = 0.0;
    for (size_t a : markers) {
      for (size_t b : markers) {
        if (a < b && !std::isnan(spreads(a, b))) largest = std::max(largest, spreads(a, b));
      }
    }
    // The groups too small to pose: with noise alone a still recording's markers split into
    // such groups too, so they are named, not taken as motion.
    std::string small;
    for (const Group& g : groups) {
      if (g.size() >= options.min_markers) continue;
      small += (small.empty() ? "" : "; ") + GroupLabels(g, labels);
    }
    const std::string min_markers = std::to_string(options.min_markers);
    throw SolveError(Kind::kTooLittleMotion,
                     "the markers make " + std::to_string(found.map.segments.size()) + " rigid group" +
                         (found.map.segments.size() == 1 ? "" : "s") + " of " + min_markers +
                         " or more markers: no two segments move against each other (the largest spread of a "
                         "pair's distance is " + Spread(largest) + ", the rigidity threshold " + Spread(threshold) +
                         "), so there is no motion to tell segments apart" +
                         (small.empty() ? ""
                                        : "; the other markers are in groups of fewer than " + min_markers +
                                              " (--min-markers), too few to pose: " + small));
  }
  return found;
}

}  // namespace pipeline
