// C3D files (c3d.org): header, parameter section and 3-D point data, from Intel, DEC and MIPS
// processors, integer or floating point.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include "mocap_io/marker_recording.h"

namespace mocap {

enum class C3dProcessor { kIntel, kDec, kMips };
const char* ToString(C3dProcessor processor);

// One parameter of the parameter section, its values decoded.
struct C3dParameter {
  std::string group;  // the group's name
  std::string name;
  std::string description;
  bool locked = false;
  int type = 0;                // -1 char, 1 byte, 2 int16, 4 float (as stored)
  std::vector<int> dimensions;  // empty for a scalar
  std::vector<double> numbers;  // for byte, int16 and float parameters, in storage order
  // For char parameters: the strings along the first dimension, trailing blanks trimmed.
  std::vector<std::string> strings;
};

// The analog channels a C3D file holds beside its points (force plates, EMG): what they are,
// not their samples.
struct C3dAnalog {
  size_t channels = 0;
  double rate = 0.0;  // samples a second
  std::vector<std::string> labels, units;  // ANALOG:LABELS (LABELS2...) and UNITS, as stated
};

struct C3dFile {
  // Points in millimetres, missing where the residual is negative. Its labels are unique: a
  // repeated label gets "_2", "_3"... and a blank one "POINT<n>".
  MarkerRecording recording;
  std::vector<std::string> stated_labels;  // the labels as the file states them, blanks trimmed
  // The points that are a model's output, not markers: those that the POINT parameters ANGLES,
  // FORCES, MOMENTS, POWERS, SCALARS and REACTIONS name, and any other that POINT:TYPE_GROUPS
  // lists as a type (Vicon's convention: Plug-in Gait stores its joint angles, forces, moments and
  // powers as points). By their labels in `recording`, in its order.
  std::vector<std::string> computed_labels;
  // Frames the file holds: the recording's, and also where it has no points (analog data only).
  size_t frames = 0;
  C3dAnalog analog;
  C3dProcessor processor = C3dProcessor::kIntel;
  bool float_data = false;
  double point_scale = 1.0;   // POINT:SCALE (or the header's), as stored
  std::vector<C3dParameter> parameters;
  // Faults the reader worked round (vendor quirks, a damaged parameter record, duplicate
  // labels): each names what it did.
  std::vector<std::string> warnings;

  // The parameter GROUP:NAME (case-insensitive), or nullptr.
  const C3dParameter* Find(const std::string& group, const std::string& name) const;
};

// Reads a whole C3D file. Throws IoError naming the file, the byte offset and the reason for a
// file that is not C3D, truncated, or whose pointers or counts cannot be right.
C3dFile ReadC3d(const std::string& path);

// The same from bytes in memory; `name` stands for the file in messages.
C3dFile ParseC3d(std::span<const std::uint8_t> bytes, const std::string& name);

// Writes a 3-D recording as C3D to the c3d.org specification: Intel byte order, float data, a
// complete POINT group (USED, SCALE, RATE, DATA_START, FRAMES, UNITS, LABELS and DESCRIPTIONS,
// then LABELS2... past 255 points), ANALOG with no channels, and TRIAL:ACTUAL_START_FIELD /
// ACTUAL_END_FIELD so that more than 65535 frames are counted; coordinates in the recording's
// units, a missing point's residual -1. ReadC3d reads it back to the same labels, rate, first
// frame and samples (to float precision). Throws std::invalid_argument for a 2-D recording or
// more than 65535 points.
void WriteC3d(std::ostream& out, const MarkerRecording& recording);

// The number of frames the file declares, from its header and parameter section alone (the
// count ReadC3d takes), for planning work over many files. Throws IoError as ReadC3d does for
// a header or parameter section that cannot be read.
size_t C3dDeclaredFrames(const std::string& path);

}  // namespace mocap
