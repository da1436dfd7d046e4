// A recording of labelled points: what every reader yields.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace mocap {

struct MarkerRecording {
  std::vector<std::string> labels;
  int dims = 3;             // 3 for motion capture, 2 for image-plane tracks
  double rate = 0.0;        // frames a second; 0 where the file does not say
  int first_frame = 1;      // the file's number for its first frame
  // Units of `samples`: readers of 3-D files normalise to millimetres.
  std::string units = "mm";
  // The units as the file states them, and how many of `units` make one of them
  // (file value = sample / file_unit_scale).
  std::string file_units = "mm";
  double file_unit_scale = 1.0;
  // frames x labels x dims, row-major; NaN marks a missing sample.
  std::vector<double> samples;

  size_t NumFrames() const { return labels.empty() ? 0 : samples.size() / (labels.size() * dims); }
  size_t NumPoints() const { return labels.size(); }
  // Coordinate `axis` of point `point` in frame `frame`.
  double& At(size_t frame, size_t point, int axis) {
    return samples[(frame * labels.size() + point) * dims + axis];
  }
  double At(size_t frame, size_t point, int axis) const {
    return samples[(frame * labels.size() + point) * dims + axis];
  }
  bool Present(size_t frame, size_t point) const { return !std::isnan(At(frame, point, 0)); }
  // Resizes to `frames` frames with every sample missing. A large recording's samples are put on
  // transparent huge pages where the system allows it: first touching a 65 MB recording a 4 KiB
  // page at a time cost 16 000 page faults, most of `info`'s time on a 43 MB C3D.
  void ResizeMissing(size_t frames);
};

}  // namespace mocap
