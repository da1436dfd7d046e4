// Any text: ParseTrc returns a recording or throws IoError, and nothing else happens.
#include <cstddef>
#include <cstdint>
#include <string>

#include "mocap_io/io_error.h"
#include "mocap_io/trc.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const mocap::TrcFile trc =
        mocap::ParseTrc(std::string(reinterpret_cast<const char*>(data), size), "fuzz.trc");
    if (trc.recording.NumSamples() != trc.recording.NumFrames() * trc.recording.NumPoints() * 3) {
      __builtin_trap();
    }
  } catch (const mocap::IoError&) {
  }
  return 0;
}
