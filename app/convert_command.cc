// `mocaptopo convert IN OUT`: a marker recording from one file format to another (C3D, TRC).
#include <spdlog/spdlog.h>

#include "commands.h"
#include "mocap_io/atomic_file.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"

namespace app {
namespace {

struct ConvertArgs {
  std::string input, output;
};

int RunConvert(const ConvertArgs& args) {
  try {
    // The output holds the points only: written over its own input it would lose the rest (a
    // C3D's analog channels and other parameters).
    mocap::CheckNotAnInput(args.output, {args.input});
    mocap::CheckWritable(args.output);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  mocap::LoadedRecording loaded;
  try {
    loaded = mocap::LoadRecording(args.input);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (const std::string& w : loaded.warnings) spdlog::warn("{}: {}", args.input, w);
  if (loaded.format == mocap::FileFormat::kBvh || loaded.format == mocap::FileFormat::kPoints2d) {
    spdlog::error("{}: convert takes marker recordings (C3D, TRC); this is {}", args.input,
                  mocap::ToString(loaded.format));
    return kExitBadInput;
  }
  if (loaded.analog && loaded.analog->channels > 0) {
    spdlog::warn("{}: its {} analog channels ({} Hz: force plates, EMG...) are not carried over; {} holds the points only",
                 args.input, loaded.analog->channels, loaded.analog->rate, args.output);
  }
  try {
    mocap::WriteMarkerFile(args.output, loaded.recording);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  spdlog::info("{} -> {}: {} markers, {} frames at {} Hz", args.input, args.output, loaded.recording.NumPoints(),
               loaded.recording.NumFrames(), loaded.recording.rate);
  return kExitOk;
}

}  // namespace

void AddConvertCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<ConvertArgs>();
  CLI::App* cmd = cli.add_subcommand("convert", "Convert a marker recording between C3D and TRC");
  cmd->footer(
      "The output's format follows its extension: .c3d (C3D to the c3d.org specification: Intel byte order, float "
      "data, a complete POINT group, LABELS2... past 255 points, TRIAL's frame range past 65535 frames) or .trc "
      "(tab-separated, OpenSim's layout). Labels, rate, first frame and missing samples carry over; coordinates are "
      "written in millimetres. Only the points carry over: a C3D's analog channels (force plates, EMG; a warning "
      "says so), events and other parameters do not, so OUT may not be IN. Written atomically: a failed conversion "
      "leaves no file.\n\n"
      "Example: mocaptopo convert trial.trc trial.c3d");
  cmd->add_option("IN", args->input, "The recording: C3D or TRC")->required();
  cmd->add_option("OUT", args->output, "The file to write: .c3d or .trc")->required();
  cmd->callback([args, exit_code] { *exit_code = RunConvert(*args); });
}

}  // namespace app
