// Which frames of a file a reader keeps.
#pragma once

#include <cstddef>
#include <limits>

namespace mocap {

// Frames [first, first + count) of the file, as far as it has them. A reader still reads and
// checks every frame; it only holds these. `info --frame 5` on a long BVH then costs neither the
// whole motion nor its forward kinematics, which were most of its time (issue #14).
struct FrameWindow {
  std::size_t first = 0;
  std::size_t count = std::numeric_limits<std::size_t>::max();

  bool Holds(std::size_t frame) const { return frame >= first && frame - first < count; }
  // How many of a file's `frames` the window holds.
  std::size_t KeptOf(std::size_t frames) const {
    return first >= frames ? 0 : (frames - first < count ? frames - first : count);
  }
};

}  // namespace mocap
