#include "mocap_io/recording_file.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>

#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "mocap_io/points2d.h"
#include "mocap_io/trc.h"

namespace mocap {

const char* ToString(FileFormat format) {
  switch (format) {
    case FileFormat::kC3d:
      return "C3D";
    case FileFormat::kTrc:
      return "TRC";
    case FileFormat::kBvh:
      return "BVH";
    case FileFormat::kPoints2d:
      return "points2d";
  }
  return "?";
}

FileFormat DetectFormat(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".c3d") return FileFormat::kC3d;
  if (extension == ".trc") return FileFormat::kTrc;
  if (extension == ".bvh") return FileFormat::kBvh;
  if (extension == ".csv") return FileFormat::kPoints2d;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path, "", "cannot open the file");
  char head[32] = {};
  in.read(head, sizeof head);
  const std::string start(head, static_cast<size_t>(in.gcount()));
  if (start.size() >= 2 && static_cast<unsigned char>(start[1]) == 0x50) return FileFormat::kC3d;
  if (start.rfind("PathFileType", 0) == 0) return FileFormat::kTrc;
  if (start.rfind("HIERARCHY", 0) == 0) return FileFormat::kBvh;
  if (start.rfind("# mocaptopo points2d", 0) == 0) return FileFormat::kPoints2d;
  throw IoError(path, "", "not a C3D, TRC, BVH or points2d file");
}

LoadedRecording LoadRecording(const std::string& path, FrameWindow keep) {
  return LoadRecording(path, DetectFormat(path), keep);
}

LoadedRecording LoadRecording(const std::string& path, FileFormat format, FrameWindow keep) {
  LoadedRecording loaded;
  loaded.format = format;
  switch (loaded.format) {
    case FileFormat::kC3d: {
      C3dFile c3d = ReadC3d(path);
      loaded.recording = std::move(c3d.recording);
      loaded.stated_labels = std::move(c3d.stated_labels);
      loaded.processor = c3d.processor;
      loaded.analog = std::move(c3d.analog);
      loaded.computed_labels = std::move(c3d.computed_labels);
      loaded.frames = c3d.frames;
      loaded.warnings = std::move(c3d.warnings);
      break;
    }
    case FileFormat::kTrc: {
      TrcFile trc = ReadTrc(path);
      loaded.recording = std::move(trc.recording);
      loaded.stated_labels = loaded.recording.labels;
      loaded.warnings = std::move(trc.warnings);
      break;
    }
    case FileFormat::kBvh: {
      loaded.skeleton = ReadBvh(path, keep, &loaded.frames);
      loaded.recording = JointPositions(*loaded.skeleton);
      loaded.stated_labels = loaded.recording.labels;
      return loaded;
    }
    case FileFormat::kPoints2d: {
      Points2d points = ReadPoints2d(path);
      loaded.recording = std::move(points.recording);
      loaded.stated_labels = loaded.recording.labels;
      break;
    }
  }
  if (loaded.format != FileFormat::kC3d) loaded.frames = loaded.recording.NumFrames();
  const size_t held = loaded.recording.NumFrames();
  if (keep.KeptOf(held) != held) loaded.recording.KeepFrames(std::min(keep.first, held), keep.KeptOf(held));
  return loaded;
}

void WriteMarkerFile(const std::string& path, const MarkerRecording& recording) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension != ".c3d" && extension != ".trc") {
    throw IoError(path, "", "cannot write markers as '" + extension + "': use .c3d or .trc");
  }
  if (recording.dims != 3) throw IoError(path, "", "C3D and TRC hold 3-D markers; this recording is 2-D");
  WriteFileAtomically(path, [&](std::ostream& out) {
    if (extension == ".c3d") {
      WriteC3d(out, recording);
    } else {
      WriteTrc(out, recording, std::filesystem::path(path).filename().string());
    }
  });
}

size_t DeclaredFrames(const std::string& path) {
  switch (DetectFormat(path)) {
    case FileFormat::kC3d:
      return C3dDeclaredFrames(path);
    case FileFormat::kTrc:
      return TrcDeclaredFrames(path);
    case FileFormat::kBvh:
    case FileFormat::kPoints2d:
      break;
  }
  return LoadRecording(path).recording.NumFrames();
}

}  // namespace mocap
