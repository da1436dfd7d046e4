// Motions from poses (Taycher et al. 2002, Section 5).
#pragma once

#include "libtopo/spm.h"

namespace topo {

// Eq. 15: M_s^{t1 t} = P_s^t (P_s^{t1})^-1, the motion of segment s from frame t1 to frame t,
// in world coordinates.
Spm MotionSinceFrame(const Spm& pose_t, const Spm& pose_t1);

// The relative pose P_{s2|s1} = (P_s1)^-1 P_s2: s2's frame expressed in s1's.
Spm RelativePose(const Spm& pose_s1, const Spm& pose_s2);

// Eq. 16: M_{s2|s1}^{t1 t} = P_{s2|s1}^t (P_{s2|s1}^{t1})^-1, the motion of s2 against s1 from
// frame t1 to t, in s1's coordinates.
Spm RelativeMotionSinceFrame(const Spm& pose_s1_t, const Spm& pose_s2_t, const Spm& pose_s1_t1,
                             const Spm& pose_s2_t1);

}  // namespace topo
