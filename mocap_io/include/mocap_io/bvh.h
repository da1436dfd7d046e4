// BVH (Biovision Hierarchy) files: a joint hierarchy and its motion.
#pragma once

#include <ostream>
#include <string>
#include <string_view>

#include "mocap_io/frame_window.h"
#include "mocap_io/skeleton.h"

namespace mocap {

// Any channel order, 3 or 6 channels (or any other count) on any joint, End Sites, several
// roots, CRLF, tabs. Throws IoError naming the file, the line and the fault. The skeleton holds
// the frames `keep` names (its num_frames counts those); *file_frames, when given, receives how
// many the file holds.
Skeleton ReadBvh(const std::string& path, FrameWindow keep = {}, size_t* file_frames = nullptr);
Skeleton ParseBvh(std::string_view text, const std::string& name, FrameWindow keep = {},
                  size_t* file_frames = nullptr);

// Writes a BVH that Blender, MotionBuilder and assimp read: tab-indented hierarchy, an End
// Site on every leaf (a zero one where the skeleton has none), and every value in its shortest
// exact decimal form so that ParseBvh gives back the same doubles.
void WriteBvh(std::ostream& out, const Skeleton& skeleton);

}  // namespace mocap
