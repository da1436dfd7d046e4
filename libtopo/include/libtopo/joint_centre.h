// Joint centres from 3-D rigid motion, and the edge weight they give (the joint-centre
// residual of O'Brien et al. 2000, "Automatic joint parameter estimation from magnetic motion
// capture data"; Kirk, O'Brien & Forsyth 2005).
#pragma once

#include <functional>
#include <optional>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "libtopo/rigid_fit.h"

namespace topo {

struct JointCentre {
  Eigen::Vector3d in_a = Eigen::Vector3d::Zero();  // the centre in segment a's frame
  Eigen::Vector3d in_b = Eigen::Vector3d::Zero();  // ... and in b's
  // rms distance between the two over the frames, each weighted as the robust loss weighs it:
  // 0 for a perfect joint
  double rms = 0.0;
  // How far they turn against each other: the rms angle of the relative rotation away from the
  // first common frame's (radians).
  double rotation_rms = 0.0;
  size_t frames = 0;
  // Where LocateHingeJoint placed it: the hinge axis the motion leaves free (unit, in a's frame),
  // along which the centre was set level with the neighbouring joints, not by the motion.
  std::optional<Eigen::Vector3d> levelled_axis_in_a;
};

struct JointFitOptions {
  int robust_iterations = 5;  // reweighting rounds of the Huber loss
  // The Huber loss's scale, in medians of the residuals. Measured with virtual markers (20
  // placements on each Bandai clip, 1 mm): 0.5-1 give the most exact trees, 2 loses 1-5 a clip
  // and 3 more; the shared marker recordings stay exact throughout.
  double huber_scale = 1.0;
  size_t min_frames = 10;
  // The joint weight credits relative rotation up to this rms angle (radians): a pair that turns
  // less than this cannot show where its joint is, and its small residual says nothing. Measured
  // with virtual markers on the Bandai clips (20 placements each, 1 mm noise): 0.02 and below rank
  // pairs by residual alone and give the most exact trees; 0.05 loses trees on the walks, 0.1 and
  // 0.2 lose most of them (trunk joints turn 0.03-0.1 rad); every value from 0.01 to 0.2 gives the
  // anatomical tree on the shared marker recordings.
  double rotation_cap = 0.02;
  // The residual is compared with the displacement the capped rotation makes this far from the
  // joint (length units): a common factor, it changes no tree, only makes the weight read as
  // log(displacement / residual).
  double lever = 100.0;
};

// The point fixed in both segments' frames: c_a, c_b minimising sum_t rho(|A_t c_a - B_t c_b|)
// over the frames both have, by iteratively reweighted least squares under a Huber loss whose
// scale follows the residuals' median (huber_scale). nullopt with fewer than min_frames common
// frames.
std::optional<JointCentre> FitJointCentre(const RigidTrack& a, const RigidTrack& b,
                                          const JointFitOptions& options = {});

// Where the least squares of FitJointCentre goes wrong: the poses are noisy, and the noise they
// add to |A_t c_a - B_t c_b| grows with the distance of c from each segment's markers, so the
// least-squares centre of a pair that turns little is pulled towards the markers (24-32 mm on
// the trunk joints of virtual markers at 1 mm). Generalised least squares weighs each frame's
// residual by the inverse of its predicted covariance, C_t(c) = A_t P_a,t(c_a) A_tᵀ +
// B_t P_b,t(c_b) B_tᵀ (PoseCovariance::AtPoint), and minimises sum_t rho(r_tᵀ C_t⁻¹ r_t), C_t
// moving with c; a weak tie to the least-squares centre holds the directions the motion leaves
// free (a hinge's axis), where the weighed sum alone would let the centre run off.
struct JointRefineOptions {
  // The tie's scale (length units, as the markers). Measured with virtual markers (20 placements
  // on each of the seven BVH clips, 1 mm): at 10 mm the median joint error falls on every clip
  // (walk 001 11.6 -> 5.3 mm, punch 10.4 -> 3.7) and the 90th percentile on five; 5 mm helps
  // CMU's knees but loosens the rest, 30-100 mm let hinge joints run along their axis.
  double tie = 10.0;
  double huber = 3.0;  // Huber scale on the whitened residual's norm (a frame's is ~sqrt(3))
  int max_iterations = 50;
};

// FitJointCentre's centre refined by generalised least squares as above. Needs both tracks'
// pose_covariance (3-D rigid fits from markers); returns `initial` unchanged otherwise, and where
// the poses are noiseless. `rms` is then the plain rms distance at the refined centre.
JointCentre RefineJointCentre(const RigidTrack& a, const RigidTrack& b, const JointCentre& initial,
                              const JointRefineOptions& options = {});

// Where the motion leaves a joint free, what its neighbours say. A hinge turns about one axis,
// and every point of that axis is as fixed in both segments as the joint: noise-free virtual
// markers on the Bandai clips, whose knees and elbows are exact hinges, put them 10-30 mm along
// it, where least squares' ridge happens to, and with noise where the noise does. A bone runs
// from joint to joint across its hinge's axis, so along that axis a joint lies level with the
// segments' other joints (points here, in a's or b's frame). Used where the direction the fit
// determines least is curved no more than z_axis² times what the poses' noise alone would curve
// it, and the next direction more than z_others² times. Chosen on virtual-marker sessions
// (seeds 1-10, 1 mm, 4 markers): the hinges' axes curve 1.0-1.3 times the noise, a ball joint's
// weakest direction 6 or more; pairs that hardly turn (chest-shoulder, neck, wrists) 0.4-3.3,
// their next direction 1.5-9. z_axis 1.3-1.5 with z_others 5 placed the joints best; z_others 3
// or 8 and z_axis 1.8 or 2 less well.
struct NeighbourJoints {
  std::vector<Eigen::Vector3d> in_a, in_b;
  double z_axis = 1.5, z_others = 5.0;
  bool empty() const { return in_a.empty() && in_b.empty(); }
};

// Where skeleton puts a joint: FitJointCentre, then RefineJointCentre.
std::optional<JointCentre> LocateJoint(const RigidTrack& a, const RigidTrack& b,
                                       const JointFitOptions& fit = {}, const JointRefineOptions& refine = {});

// Where skeleton puts a hinge: the point of the axis level with the neighbours, refined by
// RefineJointCentre without leaving that level (rms: the residual there). nullopt where the
// motion leaves no direction free as NeighbourJoints says, or the neighbours do not apply (fewer
// than two whose bones run across the axis, or they disagree on the level): LocateJoint's place
// stands there.
std::optional<JointCentre> LocateHingeJoint(const RigidTrack& a, const RigidTrack& b, const NeighbourJoints& neighbours,
                                            const JointFitOptions& fit = {}, const JointRefineOptions& refine = {});

// How far every pair turns against each other: FitJointCentre's rotation_rms without the fit
// (radians; 0 for pairs with fewer than min_frames common frames). What tells a static recording
// from a moving one, whichever weight the tree then takes.
Eigen::MatrixXd RelativeRotationRms(const std::vector<RigidTrack>& tracks, size_t min_frames);

// The "joint" edge weight of every pair: log(min(rotation_rms, rotation_cap) * lever / rms),
// large when a pair turns against each other about a point that stays fixed in both. Pairs that
// hardly turn against each other get little credit however small their residual; pairs without
// enough common frames get the matrix's lowest weight minus 1.
struct PairwiseJoints {
  Eigen::MatrixXd weight;
  Eigen::MatrixXd rotation_rms;  // radians, 0 where unknown
};
PairwiseJoints JointWeights(const std::vector<RigidTrack>& tracks, const JointFitOptions& options = {});

// Frames [begin, end) of a recording.
using FrameRange = std::pair<size_t, size_t>;

// JointWeights' weight of resamplings of the frames, each replica the ranges it draws (a frame
// drawn twice counts twice). Each pair is fitted once, on the whole recording. A replica solves
// its centre under that fit's robust weights, reweighs its frames once at that centre (the Huber
// loss, its own median), and solves again: two passes over sums of per-frame terms computed once,
// where a refit would take the equations anew and iterate the loss to convergence (issue #14).
// The turning is measured from the whole recording's first common frame. `progress` is told, on
// the calling thread, how many of the pairs are done. Where `whole` is given it receives
// JointWeights(tracks, options), the same to the bit, from the same fits: the robust fit of each
// pair is most of either's time.
std::vector<Eigen::MatrixXd> ResampledJointWeights(const std::vector<RigidTrack>& tracks,
                                                   const std::vector<std::vector<FrameRange>>& replicas,
                                                   const JointFitOptions& options = {},
                                                   const std::function<void(int done, int total)>& progress = {},
                                                   PairwiseJoints* whole = nullptr);

}  // namespace topo
