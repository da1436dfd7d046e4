#include "solve_options.h"

#include <stdexcept>

#include "found_segments.h"
#include "mocap_io/io_error.h"

namespace app {

void AddSegmentMapOptions(CLI::App* cmd, SolveArgs& args) {
  auto* segments = cmd->add_option("--segments", args.segments,
                                   R"(Segment map JSON: {"segments": {"SEGMENT": ["LABEL", ...]}}, or auto: )"
                                   "the segments found from the markers' motion, as 'segments' finds them "
                                   "(for a session, from all its trials)")
                       ->check(CLI::ExistingFile | CLI::IsMember({"auto"}));
  auto* markerset = cmd->add_option("--markerset", args.markerset,
                                    "Built-in marker set: cmu41 (CMU / Vicon 41 markers) or plugin-gait")
                        ->check(CLI::IsMember(mocap::SegmentMapPresetNames()));
  segments->excludes(markerset);
  for (CLI::Option* option : AddSegmentFindingOptions(cmd, args.finding, " (with --segments auto)")) option->needs(segments);
}

void AddSolveOptions(CLI::App* cmd, SolveArgs& args) {
  cmd->add_option("--root", args.root, "Root segment (default Pelvis when present, else the tree's centre)");
  cmd->add_option("--model", args.model,
                  "Pose model for finding the tree: auto (default: a 3-D rigid pose for every "
                  "segment of 3 or more markers, an axis without spin for those of 2; the log and "
                  "the report say which each got), rigid (3-D rigid only; segments of fewer than "
                  "3 markers are left out) or spm (the paper's 2-D scaled prismatic model of the "
                  "markers projected on the --view plane; implies --weights mi). The joints and "
                  "the BVH's motion always come from the 3-D fits.")
      ->check(CLI::IsMember({"auto", "rigid", "spm"}))
      ->capture_default_str();
  cmd->add_option("--weights", args.weights,
                  "Edge weights: joint (default with 3-D poses: log(min(turning, 0.02 rad) x 100 mm / "
                  "residual): the joint-centre residual of O'Brien et al. 2000 against how far the pair "
                  "turns, higher the more it turns (up to 0.02 rad) and the less its residual; the "
                  "tree's printed weights are these) or mi (the paper's mutual information: of 3-D relative motion, its "
                  "kernel comparing how far two motions are from sharing a fixed point, or of "
                  "2-D SPM poses with --model spm)")
      ->check(CLI::IsMember({"joint", "mi"}));
  AddRigidMiOptions(cmd, args.mi);
  cmd->add_option("--view", args.view,
                  "Projection plane for --model spm and the figures: xy, xz, yz, or auto "
                  "(default: the plane of the two coordinate axes along which the markers spread "
                  "most, which for a standing subject is the frontal or the sagittal plane)")
      ->check(CLI::IsMember({"auto", "xy", "xz", "yz"}))
      ->capture_default_str();
}

void AddRigidMiOptions(CLI::App* cmd, RigidMiArgs& args) {
  cmd->add_option("--mi", args.method,
                  "How the MI's entropies (3-D, or the paper's 2-D) sum the log density over the "
                  "frames and the kernel over the other frames: sampled (default: the densities "
                  "at some frames, each over some references, both stratified draws over the "
                  "recording from a fixed seed and scaled to all, as many as --mi-tolerance "
                  "asks; linear in frames) or exact (every frame over "
                  "every other: quadratic in frames, for small data and checks)")
      ->check(CLI::IsMember({"sampled", "exact"}))
      ->capture_default_str();
  cmd->add_option("--mi-tolerance", args.tolerance,
                  "With --mi sampled: the standard error (nats) that drawing the frames and the "
                  "references may leave in each entropy, measured from a first draw of 256 "
                  "frames over 256 references and met by further draws where needed (kinds of "
                  "motion of at most 1 024 frames are summed exactly); the 3-D MI, a difference "
                  "of three entropies, then has a standard error of at most 1.22 times it, the "
                  "paper's 2-D MI (four) of at most it. Each draw stops below its share, so that "
                  "on smooth motion the errors' rms is about 0.55 of it")
      ->check(CLI::Range(1e-6, 10.0))
      ->capture_default_str();
  cmd->add_option("--mi-references", args.references,
                  "With --mi sampled: the most references a density sums over (where even these "
                  "leave more than --mi-tolerance, the error is larger)")
      ->check(CLI::Range(size_t{64}, size_t{1} << 24))
      ->capture_default_str();
}

topo::RigidMutualInformationOptions ToRigidMiOptions(const RigidMiArgs& args) {
  topo::RigidMutualInformationOptions options;
  options.method = args.method == "exact" ? topo::MiMethod::kExact : topo::MiMethod::kSampled;
  options.sampled.tolerance = args.tolerance;
  options.sampled.most = args.references;
  return options;
}

pipeline::SkeletonSolveOptions ToSolveOptions(const SolveArgs& args) {
  using pipeline::EdgeWeights, pipeline::PoseModel, pipeline::View;
  pipeline::SkeletonSolveOptions options;
  options.model = args.model == "rigid" ? PoseModel::kRigid : args.model == "spm" ? PoseModel::kSpm : PoseModel::kAuto;
  options.weights = args.weights == "joint" ? EdgeWeights::kJoint
                    : args.weights == "mi"  ? EdgeWeights::kMi
                                            : EdgeWeights::kDefault;
  options.view = args.view == "xy"   ? View::kXy
                 : args.view == "xz" ? View::kXz
                 : args.view == "yz" ? View::kYz
                                     : View::kAuto;
  options.root = args.root;
  options.rigid_mi = ToRigidMiOptions(args.mi);
  return options;
}

mocap::SegmentMap ReadSegmentMapArgs(const SolveArgs& args) {
  if (!args.segments.empty()) return mocap::ReadSegmentMap(args.segments);
  try {
    return mocap::SegmentMapPreset(args.markerset);
  } catch (const std::invalid_argument& e) {
    throw mocap::IoError("--markerset", "", e.what());
  }
}

std::string SegmentMapSource(const SolveArgs& args) {
  if (args.AutoSegments()) return "the segments found from the motion";
  return args.segments.empty() ? "--markerset " + args.markerset : args.segments;
}

}  // namespace app
