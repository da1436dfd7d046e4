#include <filesystem>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "commands.h"
#include "libtopo/synthetic_body.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/c3d.h"
#include "mocap_io/io_error.h"
#include "mocap_io/points2d.h"
#include "mocap_io/recording_file.h"
#include "mocap_io/segment_map.h"
#include "synthetic_humanoid.h"
#include "synthetic_session.h"
#include "topology_json.h"
#include "virtual_markers.h"

namespace app {
namespace {

struct SynthArgs {
  topo::SyntheticPreset preset;
  std::uint64_t seed = 1;
  std::string output, truth;
  // humanoid only
  std::string map, bvh;
  double missing = VirtualMarkerOptions{}.missing;
  int markers = VirtualMarkerOptions{}.markers_per_segment;
  bool c3d = false;  // humanoid, session: markers as C3D whatever the name says; trials as .c3d
};

mocap::Points2d ToPoints2d(const topo::SyntheticRecording& rec) {
  mocap::Points2d points;
  points.recording.dims = 2;
  points.recording.units = "px";
  points.recording.rate = 30.0;
  for (const topo::SegmentPoints2d& segment : rec.points) {
    mocap::SegmentMap::Segment entry{segment.name, {}};
    for (size_t k = 0; k < segment.frames.front().size(); ++k) {
      entry.labels.push_back(segment.name + "/p" + std::to_string(k + 1));
      points.recording.labels.push_back(entry.labels.back());
    }
    points.segments.segments.push_back(std::move(entry));
  }
  const size_t frames = rec.points.front().frames.size();
  points.recording.ResizeMissing(frames);
  for (size_t t = 0; t < frames; ++t) {
    size_t column = 0;
    for (const topo::SegmentPoints2d& segment : rec.points) {
      for (const auto& p : segment.frames[t]) {
        points.recording.Set(t, column, 0, p->x());
        points.recording.Set(t, column, 1, p->y());
        ++column;
      }
    }
  }
  return points;
}

// The humanoid: markers beside its bones, as virtual-markers puts them on a clip.
int RunSynthHumanoid(const SynthArgs& args) {
  HumanoidOptions humanoid;
  if (args.preset.frames > 0) humanoid.frames = static_cast<size_t>(args.preset.frames);
  const mocap::Skeleton clip = SyntheticHumanoid(args.seed, humanoid);
  VirtualMarkerOptions markers;
  markers.noise_mm = args.preset.noise_sigma;
  markers.missing = args.missing;
  markers.markers_per_segment = args.markers;
  markers.mm_per_unit = 1.0;  // the clip is in millimetres already
  const VirtualMarkerSet set = MakeVirtualMarkers(clip, markers, args.seed);
  std::vector<NamedEdge> truth;
  const std::vector<mocap::SkeletonJoint>& joints = clip.joints;
  for (const auto& j : joints) {
    if (j.parent >= 0) truth.emplace_back(joints[j.parent].name, j.name);
  }
  try {
    if (args.c3d) {
      mocap::WriteFileAtomically(args.output, [&](std::ostream& out) { mocap::WriteC3d(out, set.recording); });
    } else {
      mocap::WriteMarkerFile(args.output, set.recording);
    }
    if (!args.map.empty()) {
      mocap::WriteFileAtomically(args.map, [&](std::ostream& out) { mocap::WriteSegmentMap(out, set.map); });
    }
    if (!args.bvh.empty()) mocap::WriteFileAtomically(args.bvh, [&](std::ostream& out) { mocap::WriteBvh(out, clip); });
    if (!args.truth.empty()) WriteJson(args.truth, EdgesToJson(truth));
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  spdlog::info("synth humanoid: {} segments, {} markers, {} frames at {} Hz, noise {} mm, {} % missing -> {}",
               set.map.segments.size(), set.recording.NumPoints(), clip.num_frames, humanoid.rate,
               markers.noise_mm, 100 * markers.missing, args.output);
  return kExitOk;
}

// A session: a folder with its trials (TRC), their segment map, the true tree and each trial's clip.
int RunSynthSession(const SynthArgs& args) {
  SessionOptions options;
  if (args.preset.frames > 0) options.frames = static_cast<size_t>(args.preset.frames);
  options.markers.noise_mm = args.preset.noise_sigma;
  options.markers.missing = args.missing;
  options.markers.markers_per_segment = args.markers;
  const SyntheticSession session = MakeSyntheticSession(args.seed, options);
  const std::filesystem::path dir = args.output;
  try {
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw mocap::IoError(args.output, "", "cannot create the folder: " + error.message());
    for (const SyntheticTrial& trial : session.trials) {
      mocap::WriteMarkerFile((dir / (trial.name + (args.c3d ? ".c3d" : ".trc"))).string(), trial.markers.recording);
      mocap::WriteFileAtomically((dir / (trial.name + ".clip.bvh")).string(),
                                 [&](std::ostream& out) { mocap::WriteBvh(out, trial.clip); });
    }
    mocap::WriteFileAtomically((dir / "segments.json").string(),
                               [&](std::ostream& out) { mocap::WriteSegmentMap(out, session.map); });
    WriteJson((dir / "truth.json").string(), EdgesToJson(session.truth));
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  spdlog::info("synth session: {} trials ({}), {} segments, noise {} mm, {} % missing -> {}", session.trials.size(),
               [&] {
                 std::string names;
                 for (const auto& t : session.trials) names += (names.empty() ? "" : ", ") + t.name;
                 return names;
               }(),
               session.map.segments.size(), options.markers.noise_mm, 100 * options.markers.missing, args.output);
  return kExitOk;
}

int RunSynth(const SynthArgs& args) {
  if (args.preset.name == "session") {
    if (!args.truth.empty() || !args.map.empty() || !args.bvh.empty()) {
      spdlog::error("synth session writes its map, truth and clips into the -o folder: --truth, --map and --bvh "
                    "are for the other presets");
      return kExitUsage;
    }
    if (std::filesystem::exists(args.output) && !std::filesystem::is_directory(args.output)) {
      spdlog::error("{}: synth session writes a folder, and this is a file", args.output);
      return kExitBadInput;
    }
    return RunSynthSession(args);
  }
  try {
    // Every output checked before any is written, so that a run that cannot write all fails whole.
    for (const std::string& path : {args.output, args.truth, args.map, args.bvh}) {
      if (!path.empty()) mocap::CheckWritable(path);
    }
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  if (args.preset.name == "humanoid") return RunSynthHumanoid(args);
  topo::SyntheticRecording rec;
  try {
    rec = topo::SimulatePreset(args.preset, args.seed);
  } catch (const std::invalid_argument& e) {
    spdlog::error("synth: {}", e.what());
    return kExitBadInput;
  }
  std::vector<NamedEdge> truth;
  for (const topo::BodySegment& s : rec.body.segments) {
    if (s.parent >= 0) truth.emplace_back(rec.body.segments[s.parent].name, s.name);
  }
  try {
    const mocap::Points2d points = ToPoints2d(rec);
    mocap::WriteFileAtomically(args.output,
                               [&](std::ostream& out) { mocap::WritePoints2d(out, points); });
    if (!args.truth.empty()) WriteJson(args.truth, EdgesToJson(truth));
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  spdlog::info("synth {}: {} segments, {} frames, noise {} px -> {}", args.preset.name,
               rec.body.segments.size(), rec.points.front().frames.size(),
               args.preset.noise_sigma, args.output);
  return kExitOk;
}

}  // namespace

void AddSynthCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = cli.add_subcommand("synth", "Generate synthetic bodies with their true trees: 2-D (the paper's), a humanoid, a session");
  cmd->footer("Generate a synthetic articulated body. chain3, torso5 and random are 2-D bodies like the "
      "paper's Section 6: rigid segments 40-120 px long in a 640x480 image, joined by rotational "
      "and prismatic joints, moving along random smooth trajectories; 3-6 feature points a segment "
      "with Gaussian noise, written in the points2d CSV format (frame,segment,point,x,y), which "
      "'topology' reads. humanoid is a 3-D marker recording for 'skeleton': a 15-segment adult "
      "body (the marker sets' segment names) turning every joint on smooth random trajectories, 4 "
      "markers a segment (--markers) 3-6 cm beside its bone, written as TRC in millimetres, 600 frames at "
      "60 Hz; --map writes its segment map. session is a made-up subject's capture session for "
      "'skeleton' with several inputs and 'batch': one placement of the humanoid's markers and four "
      "trials, rom (every joint, 120 frames), reach and wave (standing: pelvis and legs still) and "
      "steps (arms hanging still), written into the -o folder as <trial>.trc with segments.json, "
      "truth.json and each trial's clip as <trial>.clip.bvh."
      "\n\nExample:\n  mocaptopo synth session --seed 1 -o subject1/session1");
  cmd->add_option("PRESET", args->preset.name,
                  "chain3 (S1-S2 rotational, S2-S3 prismatic, 100 frames), torso5 (humanoid "
                  "torso, 5 segments, 150 frames), random (--segments N, 300 frames), humanoid "
                  "(3-D markers, TRC) or session (a folder of TRC trials; --frames for each)")
      ->required()
      ->check(CLI::IsMember({"chain3", "torso5", "random", "humanoid", "session"}));
  cmd->add_option("--seed", args->seed, "Random seed: the same seed gives the same file")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output,
                  "File to write: points2d CSV; for humanoid a .trc or .c3d (by its extension); a folder for session")
      ->required();
  cmd->add_flag("--c3d", args->c3d,
                "humanoid: write the markers as C3D (as -o X.c3d does); session: the trials as <trial>.c3d, not .trc");
  cmd->add_option("--truth", args->truth,
                  R"(Also write the true tree as {"edges": [{"parent": a, "child": b}, ...]})");
  cmd->add_option("--segments", args->preset.num_segments, "Segments of a random body")
      ->capture_default_str()
      ->check(CLI::Range(2, 200));
  cmd->add_option("--frames", args->preset.frames, "Frames (default: the preset's)")
      ->check(CLI::Range(3, 1000000));
  cmd->add_option("--noise", args->preset.noise_sigma,
                  "Point noise standard deviation, each coordinate: pixels, or mm for humanoid")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--map", args->map, "humanoid: also write its segment map (JSON, for skeleton --segments)");
  cmd->add_option("--bvh", args->bvh, "humanoid: also write the clip the markers were put on (BVH)");
  cmd->add_option("--missing", args->missing, "humanoid, session: fraction of marker samples dropped at random")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 0.9));
  cmd->add_option("--markers", args->markers, "humanoid, session: markers a segment")->capture_default_str()->check(CLI::Range(3, 32));
  cmd->callback([args, exit_code] { *exit_code = RunSynth(*args); });
}

}  // namespace app
