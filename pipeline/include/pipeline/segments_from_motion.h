// Rigid segments found from the motion of unlabelled (or unmapped) markers: markers that keep
// their distances to each other through a recording lie on one rigid body (Kirk, O'Brien &
// Forsyth, "Skeletal Parameter Estimation from Optical Motion Capture Data", CVPR 2005).
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "mocap_io/marker_recording.h"
#include "mocap_io/segment_map.h"

namespace pipeline {

struct SegmentFindingOptions {
  // Groups of fewer markers are left out (a rigid pose needs 3).
  size_t min_markers = 3;
  // > 0: exactly this many groups (before those under min_markers are left out); 0: as many as
  // the rigidity test finds.
  size_t segments_count = 0;
  // A pair's spread is the standard deviation of its distance. A group is rigid when the 90th
  // percentile of its pairs' spreads is at most `rigidity` noise floors, each pair measured in its
  // own: the rms of its two markers' floors, a marker's floor being its third-smallest spread to
  // another marker (what its rigid partners show). Or, with `rigidity_mm` > 0, at most that many
  // millimetres, the same for every pair. Chosen on the virtual-marker sessions of
  // scripts/session-eval.sh, seeds 1-10 (4 markers a segment, 1 mm noise): 1.05, 1.1, 1.2 and 1.3
  // gave 28, 32, 31 and 29 of 40 sessions an adjusted Rand index of 0.95 or more.
  double rigidity = 1.1;
  double rigidity_mm = 0.0;
  // A pair seen together in fewer frames than this has no spread: it neither joins nor parts.
  size_t min_common_frames = 30;
  // OpenMP threads (0: leave OpenMP's setting).
  int threads = 0;
  std::string Validate() const;
};

struct FoundSegments {
  mocap::SegmentMap map;  // S1, S2, ...: largest first, markers in recording order
  struct LeftOut {
    std::string label, reason;
  };
  std::vector<LeftOut> left_out;  // markers on no segment, and why
  double noise_floor_mm = 0.0;  // the median over markers of their floors
  // The threshold used and, per segment of `map`, its pairs' 90th percentile spread: in noise
  // floors, or in mm with SegmentFindingOptions::rigidity_mm.
  double rigidity = 0.0;
  std::vector<double> spread;
  // How many groups the eigengap of the full affinity graph's normalised Laplacian would give
  // (the largest gap among its smallest eigenvalues): reported beside the rigidity test's count.
  size_t eigengap_segments = 0;
  size_t frames = 0;  // frames the spreads were taken over, all recordings together
  // Of each segment and its nearest (the one whose union with it is most nearly rigid by the
  // spreads), the pair that rigid fits part least clearly: TestTwoBodies' z, how far the two
  // segments' own fits beat one rigid body's in standard deviations of what noise alone gives.
  // Low means the motion barely tells them apart: their markers may be one body's or mixed between
  // the two (the command line warns below 20). NaN with fewer than two segments of 3 markers.
  struct Parting {
    std::string a, b;
    double z = std::numeric_limits<double>::quiet_NaN();
  };
  Parting weakest_parting;
};

// Finds the segments from one recording or a session's trials (markers matched by label; a
// pair's spread pools the frames of every trial in which both are seen, so two segments locked in
// one trial and moving in another come apart, and leaves out a capture's glitches: where a marker
// leaps farther in a frame than it moves and back, a spike, a ghost or a label swap). The markers are split by normalised cuts of the
// pairs' affinity exp(-spread² / 2 rigidity²) until every group is rigid, then groups whose
// union is still rigid are merged. Throws SolveError: kBadInput for 2-D points or bad options,
// kTooLittleMotion when fewer than two segments move against each other (nothing moves, or too
// few frames).
FoundSegments FindSegments(const std::vector<const mocap::MarkerRecording*>& recordings,
                           const SegmentFindingOptions& options = {});

}  // namespace pipeline
