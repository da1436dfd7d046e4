// Any supported file as a marker recording: the one entry point for "read this file".
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mocap_io/c3d.h"
#include "mocap_io/frame_window.h"
#include "mocap_io/marker_recording.h"
#include "mocap_io/skeleton.h"

namespace mocap {

enum class FileFormat { kC3d, kTrc, kBvh, kPoints2d };
const char* ToString(FileFormat format);  // "C3D", "TRC", "BVH", "points2d"

// By extension (.c3d, .trc, .bvh, .csv, any case), else by the first bytes. Throws IoError
// for a file that is none of them.
FileFormat DetectFormat(const std::string& path);

struct LoadedRecording {
  FileFormat format = FileFormat::kC3d;
  // Markers in millimetres; for BVH, the joints' global positions in the file's units.
  MarkerRecording recording;
  std::vector<std::string> stated_labels;   // as the file names its points
  std::optional<C3dProcessor> processor;    // C3D only
  std::optional<C3dAnalog> analog;          // C3D only: its analog channels
  // C3D only: the points that are a model's output, not markers (C3dFile::computed_labels).
  std::vector<std::string> computed_labels;
  // Frames the file holds: the recording's, and also a C3D's with no points (analog data only).
  size_t frames = 0;
  std::optional<Skeleton> skeleton;         // BVH only
  std::vector<std::string> warnings;
};

// Throws IoError naming the file, the place and the reason. The recording (and a BVH's skeleton)
// holds the frames `keep` names; `frames` still counts the file's.
LoadedRecording LoadRecording(const std::string& path, FrameWindow keep = {});
// The same for a file whose format the caller has detected already (DetectFormat).
LoadedRecording LoadRecording(const std::string& path, FileFormat format, FrameWindow keep = {});

// Writes a 3-D recording as C3D or TRC, by the path's extension (.c3d or .trc, any case),
// atomically. Throws IoError naming the path for another extension, a 2-D recording or a file
// that cannot be written.
void WriteMarkerFile(const std::string& path, const MarkerRecording& recording);

// The frames a file holds as its header declares them, read from the header alone for C3D and
// TRC (BVH and points2d files are read whole): for planning work over many files. Throws IoError.
size_t DeclaredFrames(const std::string& path);

}  // namespace mocap
