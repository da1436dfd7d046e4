#include "libtopo/relative_motion.h"

namespace topo {

Spm MotionSinceFrame(const Spm& pose_t, const Spm& pose_t1) { return pose_t * pose_t1.Inverse(); }

Spm RelativePose(const Spm& pose_s1, const Spm& pose_s2) { return pose_s1.Inverse() * pose_s2; }

Spm RelativeMotionSinceFrame(const Spm& pose_s1_t, const Spm& pose_s2_t, const Spm& pose_s1_t1,
                             const Spm& pose_s2_t1) {
  return MotionSinceFrame(RelativePose(pose_s1_t, pose_s2_t), RelativePose(pose_s1_t1, pose_s2_t1));
}

}  // namespace topo
