// Skeletal animation through assimp: import from what it reads (BVH, FBX, glTF, Collada...)
// and export to glTF 2.0, Collada and FBX.
#pragma once

#include <string>

#include "mocap_io/skeleton.h"

namespace mocap {

// The first animation of the file, sampled at its keys, as a skeleton: joints are the animated
// nodes and the nodes between them; each joint gets six channels (Xposition Yposition Zposition
// Zrotation Yrotation Xrotation). A file without animation gives its rest pose as one frame.
// Throws IoError with assimp's message for a file it cannot read or that has no nodes.
Skeleton ImportSkeleton(const std::string& path);

// Writes the skeleton and its motion through assimp, with a skinned mesh of one thin bone shape a
// joint (one bone a joint, bound to the rest pose) so that viewers show a moving skeleton. The
// format follows the extension: .gltf (glTF 2.0 with a .bin beside it), .glb (binary glTF 2.0),
// .dae (Collada) or .fbx (ASCII FBX 7.4). Written in a temporary directory beside `path` and
// moved into place, so nothing half-written is left. Throws IoError naming the path and the reason.
void ExportSkeleton(const Skeleton& skeleton, const std::string& path);

// Throws the IoError ExportSkeleton would for an extension it cannot export or a directory that
// cannot take the file, without exporting anything.
void CheckExportable(const std::string& path);

}  // namespace mocap
