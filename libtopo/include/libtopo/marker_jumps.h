// A capture's glitches in one marker's track: a spike (one sample a kilometre off), a ghost, or a
// label swap (two markers trading labels for a stretch of frames, the commonest fault of a
// labelled capture). Each makes the marker leap farther in one frame than it moves: a jump, at the
// glitch's start and again at its end, which motion does not make.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "libtopo/order_statistics.h"

namespace topo {

struct JumpOptions {
  // A jump: farther from the marker's last sample than this many of its median steps from frame
  // to frame, and at least min_distance (length units, as the markers).
  double steps = 20.0;
  double min_distance = 10.0;
  // Samples more than this many frames apart are not compared: across a gap anything may move.
  std::size_t reach = 3;
};

// jumps[t]: how many of the marker's samples up to frame t are jumps. `position(t)` is the
// marker's place in frame t, or nullptr where it was not seen. Frames between two counts that
// differ lie on different pieces of the track. Called for every marker of every segment: the
// steps go to a buffer each thread keeps, and `jumps` is the caller's to reuse.
template <typename Position>
void JumpCounts(std::size_t frames, const Position& position, std::vector<std::uint32_t>& jumps,
                const JumpOptions& options = {}) {
  jumps.assign(frames, 0);
  thread_local std::vector<double> steps;
  steps.clear();
  for (std::size_t t = 1; t < frames; ++t) {
    const Eigen::Vector3d *a = position(t - 1), *b = position(t);
    if (a && b) steps.push_back((*b - *a).norm());
  }
  if (steps.empty()) return;
  const double bound = std::max(options.min_distance, options.steps * SelectUpperMedian(steps));
  const Eigen::Vector3d* last = nullptr;
  std::size_t last_frame = 0;
  std::uint32_t count = 0;
  for (std::size_t t = 0; t < frames; ++t) {
    if (const Eigen::Vector3d* x = position(t)) {
      if (last && t - last_frame <= options.reach) count += (*x - *last).norm() > bound;
      last = x;
      last_frame = t;
    }
    jumps[t] = count;
  }
}

// A track's pieces between jumps, and which are glitches. The longest piece is the track as it
// is; a piece that `off_level(mean, level)` says stands off it (level: the longest's mean) is a
// glitch while it lasts, unless such pieces would be more than kMostGlitched of the track's
// frames: then the jumps are the motion's own, and no piece is one. Piece: anything with
// `frames` and `Mean()`; pieces with no frames are none. glitch[c] says whether piece c is one;
// returns the level when any is.
constexpr double kMostGlitched = 0.25;
template <typename Piece, typename OffLevel>
std::optional<double> GlitchPieces(const std::vector<Piece>& pieces, const OffLevel& off_level, std::vector<char>& glitch) {
  glitch.assign(pieces.size(), 0);
  if (pieces.size() < 2) return std::nullopt;
  const Piece& longest =
      *std::max_element(pieces.begin(), pieces.end(), [](const Piece& x, const Piece& y) { return x.frames < y.frames; });
  const double level = longest.Mean();
  std::size_t frames = 0, glitched = 0;
  for (std::size_t c = 0; c < pieces.size(); ++c) {
    frames += pieces[c].frames;
    if (pieces[c].frames == 0 || !off_level(pieces[c].Mean(), level)) continue;
    glitch[c] = 1;
    glitched += pieces[c].frames;
  }
  if (glitched == 0 || static_cast<double>(glitched) > kMostGlitched * static_cast<double>(frames)) {
    std::fill(glitch.begin(), glitch.end(), 0);
    return std::nullopt;
  }
  return level;
}

}  // namespace topo
