// Conversions between mocap_io's files and libtopo's rigid bodies.
#pragma once

#include <limits>
#include <vector>

#include "libtopo/known_motion.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_fit.h"
#include "mocap_io/skeleton.h"

namespace pipeline {

// Every joint of a BVH as a rigid body with its global motion; its points are the joint's
// origin, its children's origins and its End Site.
std::vector<topo::KnownBody> KnownBodies(const mocap::Skeleton& skeleton);

// The recovered skeleton as BVH joints: the root with position and Z, Y, X rotation channels,
// the others with Z, Y, X rotations; offsets constant; an End Site at each leaf's centroid. The
// motion of frames [begin, end) (one trial of a session's skeleton), by default all of them.
mocap::Skeleton ToBvhSkeleton(const topo::RecoveredSkeleton& skeleton, double frame_time, size_t begin = 0,
                              size_t end = std::numeric_limits<size_t>::max());

}  // namespace pipeline
