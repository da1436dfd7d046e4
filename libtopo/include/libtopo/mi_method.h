// How an entropy's leave-one-out density (Eq. 13) at each sample sums the kernel over the others:
// shared by the paper's 2-D estimator and the 3-D one.
#pragma once

#include <cstddef>

namespace topo {

enum class MiMethod {
  kExact,    // every sample's density over every other sample: quadratic in frames
  kSampled,  // the densities at some samples, each over some references, both stratified draws
             // over the recording (fixed seed) and scaled to all: an estimate of the exact sum
             // whose standard error is measured and held to the tolerance below, linear in frames
};

// kSampled's draws. A kind of motion of at most `exact_up_to` samples is summed exactly (cheap
// there, and what every small recording's figures were measured with). Beyond, the density is
// evaluated at `first_points` samples, each over `first` references, and the standard error
// that each of the two draws leaves in the entropy is measured from the draw itself; while
// either exceeds half the tolerance's square, that draw grows as its error asks (by 1.25-2x),
// up to every sample and `most` references, and both are measured again. (Drawn at random, a
// first draw of 64 references underestimated the error on heavy-tailed pairs: 7 standard errors
// off on one of 2 100 2-D pairs, 2.5 at most with 128. Drawn spread, 128 left the 2-D MI low by
// 0.01-0.03 nat on average, the log of a mean over few references, which the stated error does
// not hold; 256 halve that.)
struct SampledSumOptions {
  double tolerance = 0.05;
  std::size_t exact_up_to = 1024;
  std::size_t first = 256;
  std::size_t most = 4096;
  std::size_t first_points = 256;
};

inline const char* ToString(MiMethod method) { return method == MiMethod::kExact ? "exact" : "sampled"; }

}  // namespace topo
