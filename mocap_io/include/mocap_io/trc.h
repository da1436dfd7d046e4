// TRC marker files (Motion Analysis; also written by OpenSim, Vicon and MotionBuilder).
//
//   PathFileType  4  (X/Y/Z)  name.trc
//   DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate ...
//   30.00     30.00       100        41          mm     30.00 ...
//   Frame#  Time  RFHD        LBHD ...
//                 X1  Y1  Z1  X2  Y2  Z2 ...
//   1       0.000 93.08 1542.35 -121.98 ...
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "mocap_io/marker_recording.h"

namespace mocap {

struct TrcFile {
  MarkerRecording recording;  // millimetres; blank, non-numeric or NaN cells are missing
  std::vector<std::string> warnings;
};

// Tab- or space-separated cells, CRLF or LF. Throws IoError naming the file, the line and the
// fault for an empty or truncated header, unknown units, or a malformed number.
TrcFile ReadTrc(const std::string& path);
TrcFile ParseTrc(std::string_view text, const std::string& name);

// The number of frames the header's NumFrames declares (the data rows counted where it has
// none), for planning work over many files without reading them. Throws IoError for a file that
// cannot be opened or is not TRC.
size_t TrcDeclaredFrames(const std::string& path);

// Writes a 3-D recording as a tab-separated TRC in its own units (OpenSim's layout: the five
// header lines, a blank line, then a row a frame; a missing marker's cells are left empty), which
// ParseTrc reads back to the same samples. `name` goes on the first line. Throws
// std::invalid_argument for a recording that is not 3-D.
void WriteTrc(std::ostream& out, const MarkerRecording& recording, const std::string& name);

}  // namespace mocap
