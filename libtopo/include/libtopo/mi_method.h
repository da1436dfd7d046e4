// How an entropy's leave-one-out density (Eq. 13) at each sample sums the kernel over the others:
// shared by the paper's 2-D estimator and the 3-D one.
#pragma once

#include <cstddef>

namespace topo {

enum class MiMethod {
  kExact,    // over every other sample: quadratic in frames
  kSampled,  // over a fixed number of them drawn at random (fixed seed), scaled to all: an
             // unbiased estimate of the exact sum, linear in frames; exact when a kind of motion
             // has no more samples than that
};

inline constexpr std::size_t kDefaultReferenceFrames = 1024;

inline const char* ToString(MiMethod method) { return method == MiMethod::kExact ? "exact" : "sampled"; }

}  // namespace topo
