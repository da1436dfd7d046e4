// The motion of a recovered skeleton fitted to the markers themselves (inverse kinematics): the
// bones fixed, each frame's root position and segment rotations chosen together so that the
// skeleton carries every segment's markers as close to where they were seen as it can.
#pragma once

#include <vector>

#include "libtopo/recovered_skeleton.h"
#include "libtopo/rigid_fit.h"

namespace topo {

struct SkeletonMotionOptions {
  // Gauss-Newton steps a frame, from the segments' own rotations; a step that raises the cost is
  // halved instead, which counts as one.
  int iterations = 4;
  double huber = 10.0;     // a marker this far (length units) from its place loses its pull
  // Per skeleton segment (empty: none): its joint holds one rotation against its parent in every
  // frame, the chordal mean of the segments' own relative rotations. For joints the recording
  // shows no motion at (a rigid group's edges), whose own motion is the poses' noise.
  std::vector<bool> locked;
};

// Each segment's own rigid fit turns it right but places it by the chain of joints above it, so
// every joint's residual adds up towards the limbs' ends. Here each frame's root position and
// rotations minimise sum_k rho(|x_k - y_k|) over all markers at once, x_k the marker's model
// point carried by the skeleton (its segment's rotation about its joint, the joints chained from
// the root with the constant bones), y_k where it was seen; a rotation about joint a moves every
// point x below a by w x (x - p_a), which gives the Jacobian. Each frame starts from the
// segments' own poses; where a segment was not posed (skeleton.poses holds one from another
// frame), the root is first put where the posed segment nearest below it places its joint, and
// the segment turned so that its bone reaches a posed child's joint. Replaces skeleton.poses in
// every frame; a frame's segments without any marker below them keep their rotation. A locked
// segment has no rotation of its own to fit: it turns with its parent. `markers[s]` are
// track s's markers over the same frames as the tracks (the skeleton's `track` indexes both).
void FitSkeletonMotion(RecoveredSkeleton& skeleton, const std::vector<RigidTrack>& tracks,
                       const std::vector<SegmentPoints3d>& markers, const SkeletonMotionOptions& options = {});

}  // namespace topo
