// How an entropy's leave-one-out density (Eq. 13) at each sample sums the kernel over the others:
// shared by the paper's 2-D estimator and the 3-D one.
#pragma once

#include <cstddef>

namespace topo {

enum class MiMethod {
  kExact,    // over every other sample: quadratic in frames
  kSampled,  // over references drawn at random (fixed seed), each mean scaled to all others: an
             // unbiased estimate of the exact sum, linear in frames, with as many references as
             // the tolerance below asks
};

// kSampled's references. Every sample's density is still evaluated; only the sums over the
// others are sampled. A kind of motion of at most `exact_up_to` samples is summed exactly (cheap
// there, and what every small recording's figures were measured with). Beyond, `first`
// references are drawn and the standard error they leave in the entropy is measured from the
// draw itself; while it exceeds `tolerance` (nats), as many more are drawn as that error says are
// needed, at most `most` in all, and it is measured again. (A first draw of 64 underestimated it
// on heavy-tailed pairs: 7 standard errors off on one of 2 100 2-D pairs, 2.5 at most with 128.)
struct SampledSumOptions {
  double tolerance = 0.05;
  std::size_t exact_up_to = 1024;
  std::size_t first = 128;
  std::size_t most = 4096;
};

inline const char* ToString(MiMethod method) { return method == MiMethod::kExact ? "exact" : "sampled"; }

}  // namespace topo
