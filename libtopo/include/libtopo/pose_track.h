// The poses of one rigid segment over a recording: the type that crosses from pose fitting to
// topology recovery.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "libtopo/spm.h"

namespace topo {

struct PoseTrack {
  std::string name;
  // One pose a frame, mapping the segment's own frame (origin at its points' centroid) to the
  // world; nullopt where the frame had too few points to fit one.
  std::vector<std::optional<Spm>> poses;
  // Standard deviations of one pose's rotation angle (radians) and of its origin's position
  // (length units), from the fit residuals; they set what motion is indistinguishable from noise.
  double angle_sigma = 0.0;
  double shift_sigma = 0.0;
  double rms = 0.0;  // root mean square point residual over every fitted frame (length units)
};

}  // namespace topo
