#include "synthetic_session.h"

#include <algorithm>

#include "synthetic_humanoid.h"

namespace app {

SyntheticSession MakeSyntheticSession(std::uint64_t seed, const SessionOptions& options) {
  struct Plan {
    const char* name;
    std::vector<std::string> still;
    double length;  // of options.frames
  };
  const std::vector<Plan> plans = {
      {"rom", {}, 0.4},
      {"reach", {"Pelvis", "Thigh", "Shank", "Foot"}, 1.0},
      {"wave", {"Pelvis", "Thigh", "Shank", "Foot"}, 1.0},
      {"steps", {"UpperArm", "Forearm", "Hand"}, 1.0},
  };
  SyntheticSession session;
  std::vector<mocap::Skeleton> clips;
  for (size_t k = 0; k < plans.size(); ++k) {
    HumanoidOptions humanoid;
    humanoid.frames = std::max<size_t>(10, static_cast<size_t>(static_cast<double>(options.frames) * plans[k].length));
    humanoid.still = plans[k].still;
    clips.push_back(SyntheticHumanoid(seed * 1000 + k + 1, humanoid));
  }
  VirtualMarkerOptions markers = options.markers;
  markers.mm_per_unit = 1.0;  // the humanoid is in millimetres already
  std::vector<VirtualMarkerSet> sets = MakeVirtualSession(clips, markers, seed);
  for (size_t k = 0; k < plans.size(); ++k) {
    session.trials.push_back({plans[k].name, std::move(clips[k]), std::move(sets[k])});
  }
  session.map = session.trials.front().markers.map;
  const auto& joints = session.trials.front().clip.joints;
  for (const auto& j : joints) {
    if (j.parent >= 0) session.truth.emplace_back(joints[j.parent].name, j.name);
  }
  return session;
}

}  // namespace app
