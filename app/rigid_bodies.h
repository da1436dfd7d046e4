// Conversions between mocap_io's files and libtopo's rigid bodies.
#pragma once

#include <vector>

#include "libtopo/known_motion.h"
#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_fit.h"
#include "mocap_io/skeleton.h"

namespace app {

// Every joint of a BVH as a rigid body with its global motion; its points are the joint's
// origin, its children's origins and its End Site.
std::vector<topo::KnownBody> KnownBodies(const mocap::Skeleton& skeleton);

// The recovered skeleton as BVH joints: the root with position and Z, Y, X rotation channels,
// the others with Z, Y, X rotations; offsets constant; an End Site at each leaf's centroid.
mocap::Skeleton ToBvhSkeleton(const topo::RecoveredSkeleton& skeleton, double frame_time);

}  // namespace app
