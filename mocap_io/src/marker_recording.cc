#include "mocap_io/marker_recording.h"

#include <sys/mman.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>

namespace mocap {
namespace {

// Asks for transparent huge pages on the whole 2 MiB pages inside [data, data + bytes): only
// advice, which a system without them ignores.
void AdviseHugePages(void* data, size_t bytes) {
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHugePage - 1) & ~(kHugePage - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHugePage - 1);
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
}

template <typename T>
void FillMissing(std::vector<T>& samples, size_t count) {
  if (count > samples.capacity()) {
    std::vector<T>().swap(samples);
    samples.reserve(count);  // allocated, not yet touched
    AdviseHugePages(samples.data(), count * sizeof(T));
  }
  samples.assign(count, std::numeric_limits<T>::quiet_NaN());
}

// The samples whose first coordinate is NaN, `dims` coordinates a sample.
template <typename T>
size_t CountMissing(std::span<const T> coordinates, int dims) {
  const auto stride = static_cast<size_t>(std::max(dims, 1));
  size_t missing = 0;
  for (size_t i = 0; i + stride <= coordinates.size(); i += stride) missing += std::isnan(coordinates[i]) ? 1 : 0;
  return missing;
}

}  // namespace

size_t MarkerRecording::MissingSamples() const {
  return single_ ? CountMissing(floats(), dims) : CountMissing(doubles(), dims);
}

void MarkerRecording::ResizeMissing(size_t frames, Precision precision) {
  const size_t count = frames * labels.size() * static_cast<size_t>(dims);
  single_ = precision == Precision::kSingle;
  if (single_) {
    std::vector<double>().swap(doubles_);
    FillMissing(floats_, count);
  } else {
    std::vector<float>().swap(floats_);
    FillMissing(doubles_, count);
  }
}

void MarkerRecording::AssignDoubles(std::vector<double> samples) {
  single_ = false;
  std::vector<float>().swap(floats_);
  doubles_ = std::move(samples);
}

void MarkerRecording::Scale(double factor) {
  for (double& v : doubles_) v *= factor;
  for (float& v : floats_) v = static_cast<float>(v * factor);
}

void MarkerRecording::KeepFrames(size_t begin, size_t count) {
  const size_t row = labels.size() * static_cast<size_t>(dims);
  const auto keep = [&](auto& samples) {
    samples.erase(samples.begin() + static_cast<std::ptrdiff_t>(std::min(samples.size(), (begin + count) * row)), samples.end());
    samples.erase(samples.begin(), samples.begin() + static_cast<std::ptrdiff_t>(std::min(samples.size(), begin * row)));
  };
  keep(doubles_);
  keep(floats_);
}

void MarkerRecording::KeepPoints(const std::vector<size_t>& points) {
  const size_t frames = NumFrames(), row = labels.size() * static_cast<size_t>(dims), d = static_cast<size_t>(dims);
  const auto keep = [&](auto& samples) {
    if (samples.empty()) return;
    // In place, frame by frame: each kept sample moves to an index no later than its own.
    size_t to = 0;
    for (size_t t = 0; t < frames; ++t) {
      for (const size_t p : points) {
        for (size_t a = 0; a < d; ++a) samples[to++] = samples[t * row + p * d + a];
      }
    }
    samples.resize(to);
  };
  keep(doubles_);
  keep(floats_);
  std::vector<std::string> kept;
  for (const size_t p : points) kept.push_back(labels[p]);
  labels = std::move(kept);
}

size_t MarkerRecording::LeaveOutPoints(const std::vector<std::string>& points) {
  const std::set<std::string> out(points.begin(), points.end());
  std::vector<size_t> kept;
  for (size_t p = 0; p < labels.size(); ++p) {
    if (!out.count(labels[p])) kept.push_back(p);
  }
  const size_t left_out = labels.size() - kept.size();
  if (left_out > 0) KeepPoints(kept);
  return left_out;
}

}  // namespace mocap
