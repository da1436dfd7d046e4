#include <iostream>
#include <optional>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "commands.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"

namespace app {
namespace {

struct InfoArgs {
  std::string input;
  bool json = false;
  std::optional<long> frame;
};

double MissingFraction(const mocap::MarkerRecording& rec) {
  const size_t total = rec.NumFrames() * rec.NumPoints();
  return total == 0 ? 0.0 : static_cast<double>(rec.MissingSamples()) / static_cast<double>(total);
}

int RunInfo(const InfoArgs& args) {
  mocap::LoadedRecording loaded;
  // A BVH's joints are present in every frame, so describing it needs no frame but the one shown;
  // its whole motion and forward kinematics were most of `info`'s time (issue #14).
  mocap::FrameWindow keep;
  try {
    const mocap::FileFormat format = mocap::DetectFormat(args.input);
    if (format == mocap::FileFormat::kBvh) {
      keep = {static_cast<size_t>(std::max(args.frame.value_or(0), 0L)), args.frame ? 1U : 0U};
    }
    loaded = mocap::LoadRecording(args.input, format, keep);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (const std::string& w : loaded.warnings) spdlog::warn("{}: {}", args.input, w);
  const mocap::MarkerRecording& rec = loaded.recording;
  const bool bvh = loaded.format == mocap::FileFormat::kBvh;
  const size_t frames = bvh ? loaded.frames : rec.NumFrames();
  if (args.frame && (*args.frame < 0 || static_cast<size_t>(*args.frame) >= frames)) {
    if (rec.NumPoints() == 0) {
      spdlog::error("{}: --frame: the file has no points", args.input);
      return kExitBadInput;
    }
    spdlog::error("{}: --frame {} is out of range: the file has frames 0 to {}", args.input,
                  *args.frame, static_cast<long>(frames) - 1);
    return kExitBadInput;
  }
  nlohmann::json info{{"file", args.input},
                      {"format", mocap::ToString(loaded.format)},
                      {"frames", loaded.frames},
                      {"points", rec.NumPoints()},
                      {"rate", rec.rate},
                      {"first_frame", rec.first_frame},
                      {"labels", loaded.stated_labels},
                      {"units", bvh ? nlohmann::json(nullptr) : nlohmann::json(rec.file_units)},
                      {"missing_fraction", MissingFraction(rec)}};
  if (loaded.processor) info["processor"] = mocap::ToString(*loaded.processor);
  if (loaded.format == mocap::FileFormat::kC3d) info["computed_labels"] = loaded.computed_labels;
  if (loaded.analog) {
    info["analog"] = {{"channels", loaded.analog->channels},
                      {"rate", loaded.analog->rate},
                      {"labels", loaded.analog->labels},
                      {"units", loaded.analog->units}};
  }
  if (args.frame) {
    const auto t = static_cast<size_t>(*args.frame) - keep.first;
    nlohmann::json xyz = nlohmann::json::array();
    for (size_t p = 0; p < rec.NumPoints(); ++p) {
      if (!rec.Present(t, p)) {
        xyz.push_back(nullptr);
        continue;
      }
      // In the file's own units.
      xyz.push_back({rec.At(t, p, 0) / rec.file_unit_scale, rec.At(t, p, 1) / rec.file_unit_scale,
                     rec.dims > 2 ? rec.At(t, p, 2) / rec.file_unit_scale : 0.0});
    }
    info["frame"] = *args.frame;
    info["xyz"] = std::move(xyz);
  }
  if (args.json) {
    std::cout << info.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << args.input << "\n  format      " << info["format"].get<std::string>();
  if (loaded.processor) std::cout << " (" << mocap::ToString(*loaded.processor) << " processor)";
  std::cout << "\n  frames      " << loaded.frames << " from frame " << rec.first_frame
            << "\n  " << (bvh ? "joints      " : "points      ") << rec.NumPoints()
            << "\n  rate        " << rec.rate << " Hz"
            << "\n  units       " << (bvh ? "(not stated)" : rec.file_units)
            << "\n  missing     " << 100.0 * info["missing_fraction"].get<double>() << " % of samples\n  labels     ";
  for (const std::string& label : loaded.stated_labels) std::cout << ' ' << label;
  std::cout << "\n";
  if (!loaded.computed_labels.empty()) {
    std::cout << "  computed    " << loaded.computed_labels.size()
              << " of the points are a model's output (angles, forces, moments, powers), not markers:";
    for (const std::string& label : loaded.computed_labels) std::cout << ' ' << label;
    std::cout << "\n";
  }
  if (loaded.analog && loaded.analog->channels > 0) {
    std::cout << "  analog      " << loaded.analog->channels << " channels at " << loaded.analog->rate << " Hz:";
    for (size_t k = 0; k < loaded.analog->labels.size(); ++k) {
      const std::string& unit = k < loaded.analog->units.size() ? loaded.analog->units[k] : "";
      std::cout << ' ' << (loaded.analog->labels[k].empty() ? "(unnamed)" : loaded.analog->labels[k])
                << (unit.empty() ? "" : " (" + unit + ")");
    }
    std::cout << "\n";
  }
  if (args.frame) std::cout << "  frame " << *args.frame << ": " << info["xyz"].dump() << "\n";
  return kExitOk;
}

}  // namespace

void AddInfoCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<InfoArgs>();
  CLI::App* cmd = cli.add_subcommand(
      "info", "Describe a C3D, TRC, BVH or points2d file: format, frames, points, rate, units, labels");
  cmd->footer(
      "A BVH's points are its joints. For C3D also the processor, the analog channels (force plates, EMG: their "
      "count, rate, labels and units), and the points that are a model's output rather than markers (the joint "
      "angles, forces, moments and powers that Plug-in Gait stores as points, which POINT:ANGLES, FORCES, MOMENTS, "
      "POWERS, SCALARS, REACTIONS or TYPE_GROUPS name; skeleton, segments and batch leave them out); a C3D with "
      "analog data only shows the frames its header declares.\n\n"
      "Example: mocaptopo info trial.c3d --json");
  cmd->add_option("FILE", args->input, "The file to describe")->required();
  cmd->add_flag("--json", args->json,
                "Print JSON: frames, points, rate, first_frame (the file's 1-based number of its "
                "first frame), labels, units (as the file states them; null for BVH); for C3D also processor, "
                "analog {channels, rate, labels, units} and computed_labels (points that are not markers)");
  cmd->add_option("--frame", args->frame,
                  "Also give \"xyz\": one [x, y, z] or null (missing) a point in this 0-based "
                  "frame, in the file's own units (a BVH's joint positions by forward kinematics)");
  cmd->callback([args, exit_code] { *exit_code = RunInfo(*args); });
}

}  // namespace app
