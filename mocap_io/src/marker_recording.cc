#include "mocap_io/marker_recording.h"

#include <sys/mman.h>

#include <cstdint>
#include <limits>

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

}  // namespace

void MarkerRecording::ResizeMissing(size_t frames) {
  const size_t count = frames * labels.size() * dims;
  if (count > samples.capacity()) {
    std::vector<double>().swap(samples);
    samples.reserve(count);  // allocated, not yet touched
    AdviseHugePages(samples.data(), count * sizeof(double));
  }
  samples.assign(count, std::numeric_limits<double>::quiet_NaN());
}

}  // namespace mocap
