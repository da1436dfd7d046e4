// Kernel density estimates of motion entropy (Taycher et al. 2002, Sections 4.2-4.3).
#pragma once

#include <span>

#include "libtopo/mi_method.h"
#include "libtopo/scaled_twist.h"

namespace topo {

struct EntropyOptions {
  // Lower bound on the centre kernel K_R's bandwidth, in length units: without one, an exact
  // joint's centres coincide and the entropy is -infinity. (Raising it to the noise's spread of
  // the centres was measured to cost exact trees: 90 -> 74 of 100 random bodies.)
  double min_centre_bandwidth = 1e-6;
  // Lower bound on the direction kernel K_T's bandwidth, in radians.
  double min_direction_bandwidth = 1e-3;
  // Leave-one-out estimate; false evaluates each sample's density with itself included
  // (resubstitution), which is biased low.
  bool leave_one_out = true;
  // How each density sums the kernel over the other samples (see mi_method.h).
  MiMethod method = MiMethod::kSampled;
  SampledSumOptions sampled;  // with kSampled
};

// Silverman's rule of thumb for a Gaussian kernel in `dims` dimensions (Silverman 1986,
// "Density Estimation", Eq. 4.14): h = (4 / (n (d + 2)))^(1 / (d + 4)) sigma, with the robust
// scale sigma = min(standard deviation, interquartile range / 1.349) of Eq. 3.30.
// Requires at least 2 values.
double SilvermanBandwidth(std::span<const double> values, int dims);

// H(tau): the entropy of a sample of scaled twists under the density of Eq. 13 with the kernel
// of Eq. 14: a Gaussian K_R on the centres of rotation/expansion, a Gaussian K_T on the
// directions of translation, zero across the two kinds, and identities (condition 4) as one
// atom equidistant from every other motion. Requires at least 2 samples.
double ScaledTwistEntropy(std::span<const ScaledTwist> taus, const EntropyOptions& options = {});

// H(xi) = H(tau) - E[log det A] (Eq. 12), with log det A from Eq. 6 (zero for identities).
double TwistEntropy(std::span<const ScaledTwist> taus, const EntropyOptions& options = {});

}  // namespace topo
