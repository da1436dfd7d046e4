// Any text: ParseBvh returns a skeleton or throws IoError; a skeleton it returns has forward
// kinematics and writes back to the same values.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mocap::Skeleton skeleton;
  try {
    skeleton = mocap::ParseBvh(std::string(reinterpret_cast<const char*>(data), size), "fuzz.bvh");
  } catch (const mocap::IoError&) {
    return 0;
  }
  if (skeleton.num_frames > 0) (void)mocap::GlobalPoses(skeleton, skeleton.num_frames - 1);
  std::ostringstream out;
  mocap::WriteBvh(out, skeleton);
  try {
    if (mocap::ParseBvh(out.str(), "rewritten.bvh").motion != skeleton.motion) __builtin_trap();
  } catch (const mocap::IoError&) {
    __builtin_trap();  // what we write, we read
  }
  return 0;
}
