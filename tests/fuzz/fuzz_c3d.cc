// Any bytes: ParseC3d returns a recording or throws IoError, and nothing else happens.
#include <cstddef>
#include <cstdint>

#include "mocap_io/c3d.h"
#include "mocap_io/io_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const mocap::C3dFile c3d = mocap::ParseC3d({data, size}, "fuzz.c3d");
    // Touch every sample, so that a wrong size would show.
    double sum = 0.0;
    for (const float v : c3d.recording.floats()) sum += v;
    for (const double v : c3d.recording.doubles()) sum += v;
    (void)sum;
  } catch (const mocap::IoError&) {
  }
  return 0;
}
