// A recording of labelled points: what every reader yields.
#pragma once

#include <cmath>
#include <span>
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
  // How the samples are held: a float C3D's points in millimetres in single precision, which is
  // all the file holds (half the memory: issue #14); the rest in double.
  enum class Precision { kDouble, kSingle };

  size_t NumFrames() const { return labels.empty() ? 0 : NumSamples() / (labels.size() * dims); }
  size_t NumPoints() const { return labels.size(); }
  size_t NumSamples() const { return single_ ? floats_.size() : doubles_.size(); }
  Precision precision() const { return single_ ? Precision::kSingle : Precision::kDouble; }

  // Coordinate `axis` of point `point` in frame `frame`; NaN marks a missing sample.
  double At(size_t frame, size_t point, int axis) const {
    const size_t i = Index(frame, point, axis);
    return single_ ? floats_[i] : doubles_[i];
  }
  void Set(size_t frame, size_t point, int axis, double value) {
    const size_t i = Index(frame, point, axis);
    if (single_) {
      floats_[i] = static_cast<float>(value);
    } else {
      doubles_[i] = value;
    }
  }
  bool Present(size_t frame, size_t point) const { return !std::isnan(At(frame, point, 0)); }
  // How many of the NumFrames() x NumPoints() samples are missing: one pass over the samples
  // (Present() a sample at a time took a tenth of `info`'s time on a 43 MB C3D).
  size_t MissingSamples() const;

  // Resizes to `frames` frames with every sample missing. A large recording's samples are put on
  // transparent huge pages where the system allows it: first touching a 65 MB recording a 4 KiB
  // page at a time cost 16 000 page faults, most of `info`'s time on a 43 MB C3D.
  void ResizeMissing(size_t frames, Precision precision = Precision::kDouble);
  // The samples in bulk (frames x labels x dims, row-major), for readers filling them: the span
  // of the other precision is empty.
  std::span<double> doubles() { return doubles_; }
  std::span<const double> doubles() const { return doubles_; }
  std::span<float> floats() { return floats_; }
  std::span<const float> floats() const { return floats_; }
  // Takes double samples as they are (frames x labels x dims).
  void AssignDoubles(std::vector<double> samples);
  // Multiplies every sample by `factor`.
  void Scale(double factor);
  // Keeps frames [begin, begin + count) alone.
  void KeepFrames(size_t begin, size_t count);
  // Keeps the points `points` alone (indices, increasing), with their labels.
  void KeepPoints(const std::vector<size_t>& points);
  // Leaves out the points of these labels (those it has); returns how many it had.
  size_t LeaveOutPoints(const std::vector<std::string>& points);

 private:
  size_t Index(size_t frame, size_t point, int axis) const {
    return (frame * labels.size() + point) * static_cast<size_t>(dims) + static_cast<size_t>(axis);
  }
  bool single_ = false;
  std::vector<double> doubles_;
  std::vector<float> floats_;
};

}  // namespace mocap
