// `import mocaptopo`: the readers, the writers and the skeleton solve as Python calls, for
// analyses scripted with numpy. A thin layer: every result comes from the same C++ the command
// line runs (mocap_io, pipeline::SolveSkeleton, the report `skeleton` writes).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/c3d.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"
#include "mocap_io/segment_map.h"
#include "mocap_io/trc.h"
#include "found_segments.h"
#include "pipeline/segments_from_motion.h"
#include "pipeline/skeleton_solve.h"
#include "skeleton_report.h"
#include "solve_options.h"

namespace py = pybind11;

namespace {

// Text from files (labels, messages naming them) as Python text: UTF-8, with any byte that is
// not replaced rather than raising (C3D labels are often Latin-1).
py::str Text(const std::string& text) {
  return py::reinterpret_steal<py::str>(PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "replace"));
}

py::list Texts(const std::vector<std::string>& texts) {
  py::list list;
  for (const auto& t : texts) list.append(Text(t));
  return list;
}

// A recording as read: its markers (or a BVH's joints), and where it came from.
struct Recording {
  mocap::MarkerRecording markers;
  std::string name;    // the file's name without its extension: a session's trial name
  std::string path;    // the file read, or "" for one made in Python
  std::string format;  // "C3D", "TRC", "BVH", "points2d", or "" for one made in Python
  std::vector<std::string> stated_labels;  // as the file states them (labels are made unique)
  // A C3D's points that are a model's output, not markers: solve and segments leave them out.
  std::vector<std::string> computed_labels;
  std::vector<std::string> warnings;
};

// The points as a numpy array frames x points x dims over the recording's own samples (no copy),
// in their own precision (float32 from a float C3D in millimetres, float64 otherwise); the array
// keeps the recording alive.
template <typename T>
py::array PointsAs(T* samples, const Recording& r, const py::object& self) {
  const auto frames = static_cast<py::ssize_t>(r.markers.NumFrames());
  const auto points = static_cast<py::ssize_t>(r.markers.NumPoints());
  const auto dims = static_cast<py::ssize_t>(r.markers.dims);
  const auto d = static_cast<py::ssize_t>(sizeof(T));
  return py::array_t<T>({frames, points, dims}, {points * dims * d, dims * d, d}, samples, self);
}

py::array Points(const py::object& self) {
  Recording& r = self.cast<Recording&>();
  if (r.markers.precision() == mocap::MarkerRecording::Precision::kSingle) {
    return PointsAs(r.markers.floats().data(), r, self);
  }
  return PointsAs(r.markers.doubles().data(), r, self);
}

std::shared_ptr<Recording> Read(const std::string& path) {
  mocap::LoadedRecording loaded;
  {
    py::gil_scoped_release release;
    loaded = mocap::LoadRecording(path);
  }
  auto r = std::make_shared<Recording>();
  r->markers = std::move(loaded.recording);
  r->name = std::filesystem::path(path).stem().string();
  r->path = path;
  r->format = mocap::ToString(loaded.format);
  r->stated_labels = std::move(loaded.stated_labels);
  r->computed_labels = std::move(loaded.computed_labels);
  r->warnings = std::move(loaded.warnings);
  return r;
}

// A segment map from a dict {segment: [labels]}, a preset's name, or a JSON map's path.
mocap::SegmentMap ToSegmentMap(const py::object& segments) {
  mocap::SegmentMap map;
  if (py::isinstance<py::dict>(segments)) {
    for (const auto& [name, labels] : segments.cast<py::dict>()) {
      map.segments.push_back({py::str(name), labels.cast<std::vector<std::string>>()});
    }
    return map;
  }
  const std::string text = segments.cast<std::string>();
  for (const std::string& preset : mocap::SegmentMapPresetNames()) {
    if (text == preset) return mocap::SegmentMapPreset(text);
  }
  return mocap::ReadSegmentMap(text);
}

// One of `choices`, else a ValueError naming the option.
std::string Choice(const py::handle& value, const char* option, const std::vector<std::string>& choices) {
  const std::string v = value.cast<std::string>();
  if (std::find(choices.begin(), choices.end(), v) != choices.end()) return v;
  std::string list;
  for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
  throw py::value_error(std::string(option) + " must be one of " + list + ", not '" + v + "'");
}

// The options as the command line maps them (app::ToSolveOptions), and those only the library has.
pipeline::SkeletonSolveOptions ToOptions(const py::kwargs& kwargs) {
  app::SolveArgs args;
  int threads = 0;
  std::optional<int> replicas;
  bool fit_motion = true;
  for (const auto& [key_object, value] : kwargs) {
    const std::string key = py::str(key_object);
    if (key == "model") {
      args.model = Choice(value, "model", {"auto", "rigid", "spm"});
    } else if (key == "weights") {
      args.weights = Choice(value, "weights", {"default", "joint", "mi"});
    } else if (key == "root") {
      args.root = value.cast<std::string>();
    } else if (key == "view") {
      args.view = Choice(value, "view", {"auto", "xy", "xz", "yz"});
    } else if (key == "threads") {
      threads = value.cast<int>();
    } else if (key == "fit_motion") {
      fit_motion = value.cast<bool>();
    } else if (key == "bootstrap_replicas") {
      replicas = value.cast<int>();
    } else {
      throw py::type_error("solve() got an unexpected option '" + key +
                           "' (model, weights, root, view, threads, fit_motion, bootstrap_replicas)");
    }
  }
  pipeline::SkeletonSolveOptions options = app::ToSolveOptions(args);
  options.threads = threads;
  options.fit_motion = fit_motion;
  if (replicas) options.bootstrap.replicas = *replicas;
  if (const std::string fault = options.Validate(); !fault.empty()) throw py::value_error(fault);
  return options;
}

// The solve's outcome, with the report the command line writes.
struct Solution {
  pipeline::SkeletonSolution solution;
  nlohmann::json report;

  size_t UsedTrial(const py::object& trial) const {
    std::vector<size_t> used;
    for (size_t k = 0; k < solution.trials.size(); ++k) {
      if (solution.trials[k].rejected.empty()) used.push_back(k);
    }
    if (py::isinstance<py::str>(trial)) {
      const std::string name = trial.cast<std::string>();
      for (const size_t k : used) {
        if (solution.trials[k].name == name) return k;
      }
      throw py::key_error("no used trial named '" + name + "'");
    }
    const auto k = trial.cast<long>();
    if (k < 0 || static_cast<size_t>(k) >= solution.trials.size()) throw py::index_error("no trial " + std::to_string(k));
    if (!solution.trials[static_cast<size_t>(k)].rejected.empty()) {
      throw py::value_error("trial " + std::to_string(k) + " was left out: " + solution.trials[static_cast<size_t>(k)].rejected);
    }
    return static_cast<size_t>(k);
  }

  std::string Bvh(const py::object& trial) const {
    std::ostringstream out;
    mocap::WriteBvh(out, solution.TrialBvh(UsedTrial(trial)));
    return out.str();
  }
};

// JSON to Python through its text: the same dict json.loads gives of the CLI's file.
py::object ToPython(const nlohmann::json& json) { return py::module_::import("json").attr("loads")(json.dump()); }

// One recording, or a list of them (a session's trials).
std::vector<std::shared_ptr<Recording>> RecordingList(const py::object& recordings, const char* function) {
  std::vector<std::shared_ptr<Recording>> list;
  if (py::isinstance<Recording>(recordings)) {
    list.push_back(recordings.cast<std::shared_ptr<Recording>>());
  } else {
    for (const auto& r : recordings) list.push_back(r.cast<std::shared_ptr<Recording>>());
  }
  if (list.empty()) throw py::value_error(std::string(function) + "() needs at least one recording");
  return list;
}

std::vector<pipeline::Trial> Trials(const std::vector<std::shared_ptr<Recording>>& list) {
  std::vector<pipeline::Trial> trials;
  for (const auto& r : list) {
    trials.push_back({r->name.empty() ? "trial" + std::to_string(trials.size() + 1) : r->name, r->markers, r->path});
    trials.back().recording.LeaveOutPoints(r->computed_labels);  // as the command line does
  }
  return trials;
}

std::shared_ptr<Solution> Solve(const py::object& recordings, const py::object& segments, const py::kwargs& kwargs) {
  const std::vector<std::shared_ptr<Recording>> list = RecordingList(recordings, "solve");
  const bool found = py::isinstance<py::str>(segments) && segments.cast<std::string>() == "auto";
  mocap::SegmentMap map = found ? mocap::SegmentMap{} : ToSegmentMap(segments);
  const pipeline::SkeletonSolveOptions options = ToOptions(kwargs);
  const std::vector<pipeline::Trial> trials = Trials(list);
  auto result = std::make_shared<Solution>();
  {
    py::gil_scoped_release release;
    const pipeline::SegmentFindingOptions finding;
    std::optional<pipeline::FoundSegments> segments_found;
    if (found) {
      segments_found = app::FindTrialSegments(trials, finding);
      map = segments_found->map;
    }
    result->solution = pipeline::SolveSkeleton(trials, map, options);
    result->report = app::SkeletonReport(result->solution);
    if (segments_found) {
      result->report["segments_found"] = nlohmann::json::parse(app::FoundSegmentsJson(*segments_found, finding, {}).dump());
    }
  }
  return result;
}

// The segments found from the recordings' motion, as `mocaptopo segments` writes them.
py::object Segments(const py::object& recordings, size_t min_markers, size_t segments_count, double rigidity,
                    double rigidity_mm) {
  pipeline::SegmentFindingOptions finding;
  finding.min_markers = min_markers;
  finding.segments_count = segments_count;
  finding.rigidity = rigidity;
  finding.rigidity_mm = rigidity_mm;
  const std::vector<pipeline::Trial> trials = Trials(RecordingList(recordings, "segments"));
  std::vector<std::string> names;
  for (const auto& t : trials) names.push_back(t.name);
  std::string json;
  {
    py::gil_scoped_release release;
    json = app::FoundSegmentsJson(app::FindTrialSegments(trials, finding), finding, names).dump();
  }
  return py::module_::import("json").attr("loads")(json);
}

void WriteRecording(const Recording& r, const std::string& path, bool c3d) {
  py::gil_scoped_release release;
  mocap::WriteFileAtomically(path, [&](std::ostream& out) {
    if (c3d) {
      mocap::WriteC3d(out, r.markers);
    } else {
      mocap::WriteTrc(out, r.markers, std::filesystem::path(path).filename().string());
    }
  });
}

}  // namespace

PYBIND11_MODULE(mocaptopo, m) {
  m.doc() =
      "mocaptopo: motion-capture recordings to skeletons.\n\n"
      "read(path) -> Recording; solve(recordings, segments, **options) -> Solution;\n"
      "write_trc(recording, path), write_c3d(recording, path). Errors in files raise FormatError\n"
      "(with .file, .place, .reason); a recording that cannot be solved raises SolveError.";

  // The readers' errors: a ValueError naming the file, the place in it and the reason.
  static py::exception<mocap::IoError> format_error(m, "FormatError", PyExc_ValueError);
  static py::exception<pipeline::SolveError> solve_error(m, "SolveError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const mocap::IoError& e) {
      py::object error = py::reinterpret_borrow<py::object>(format_error.ptr())(Text(e.what()));
      error.attr("file") = Text(e.path());
      error.attr("place") = Text(e.where());
      error.attr("reason") = Text(e.reason());
      PyErr_SetObject(format_error.ptr(), error.ptr());
    } catch (const pipeline::SolveError& e) {
      const char* kind = e.kind() == pipeline::SolveError::Kind::kBadInput        ? "bad_input"
                         : e.kind() == pipeline::SolveError::Kind::kMapDoesNotFit ? "map_does_not_fit"
                                                                                  : "too_little_motion";
      py::object error = py::reinterpret_borrow<py::object>(solve_error.ptr())(Text(e.what()));
      error.attr("kind") = kind;
      PyErr_SetObject(solve_error.ptr(), error.ptr());
    }
  });

  py::class_<Recording, std::shared_ptr<Recording>>(m, "Recording",
                                                    "Labelled points over frames: markers in mm, or a BVH's joints")
      .def_property_readonly("labels", [](const Recording& r) { return Texts(r.markers.labels); },
                             "One a point, unique (a repeated label gets _2, _3...): what segment maps match")
      .def_property_readonly("stated_labels", [](const Recording& r) { return Texts(r.stated_labels); },
                             "The labels as the file states them")
      .def_property_readonly("computed_labels", [](const Recording& r) { return Texts(r.computed_labels); },
                             "A C3D's points that are a model's output (Plug-in Gait's angles, forces, moments, "
                             "powers), not markers: solve and segments leave them out")
      .def_property_readonly("file_units", [](const Recording& r) { return Text(r.markers.file_units); },
                             "The units the file states; .points are in .units")
      .def_property_readonly("file_unit_scale", [](const Recording& r) { return r.markers.file_unit_scale; },
                             "How many of .units make one of .file_units")
      .def_property_readonly("rate", [](const Recording& r) { return r.markers.rate; }, "Frames a second (0: unstated)")
      .def_property_readonly("first_frame", [](const Recording& r) { return r.markers.first_frame; },
                             "The file's number of its first frame")
      .def_property_readonly("units", [](const Recording& r) { return Text(r.markers.units); },
                             "Units of .points (mm for C3D and TRC)")
      .def_property_readonly("format", [](const Recording& r) { return r.format; })
      .def_property_readonly("path", [](const Recording& r) { return r.path; },
                             "The file it was read from (a session's report gives it as each trial's \"file\")")
      .def_property_readonly("warnings", [](const Recording& r) { return Texts(r.warnings); },
                             "What the reader worked round")
      .def_property("name", [](const Recording& r) { return r.name; },
                    [](Recording& r, const std::string& name) { r.name = name; },
                    "The trial's name in a session (the file's name without its extension)")
      .def_property_readonly("points", &Points,
                             "numpy array, frames x points x 3 (2 for points2d), NaN where missing; a view of the "
                             "recording's own samples, not a copy, in their own precision: float32 from a float C3D in "
                             "millimetres (the file holds no more), float64 otherwise")
      .def("__repr__", [](const Recording& r) {
        return "<mocaptopo.Recording " + r.name + ": " + std::to_string(r.markers.NumPoints()) + " points, " +
               std::to_string(r.markers.NumFrames()) + " frames>";
      });

  py::class_<Solution, std::shared_ptr<Solution>>(m, "Solution", "A solved skeleton and the evidence behind it")
      .def_property_readonly("tree",
                             [](const Solution& s) {
                               std::vector<std::pair<std::string, std::string>> tree;
                               const auto& t = s.solution.topology;
                               for (const auto& e : t.edges) tree.emplace_back(t.segments[e.parent], t.segments[e.child]);
                               return tree;
                             },
                             "[(parent, child), ...] from the root down")
      .def_property_readonly("edges", [](const Solution& s) { return ToPython(s.report.at("edges")); },
                             "Per tree edge: parent, child, weight, confidence, alternatives, undetermined, rigid, joint centre")
      .def_property_readonly("trials", [](const Solution& s) { return ToPython(s.report.at("trials")); })
      .def("report", [](const Solution& s) { return ToPython(s.report); },
           "The report 'skeleton --json' writes, as a dict")
      .def("bvh", &Solution::Bvh, py::arg("trial") = 0, "The skeleton with a trial's motion (index or name), as BVH text")
      .def(
          "write_bvh",
          [](const Solution& s, const py::object& trial, const std::string& path) {
            const mocap::Skeleton bvh = s.solution.TrialBvh(s.UsedTrial(trial));
            py::gil_scoped_release release;
            mocap::WriteFileAtomically(path, [&](std::ostream& out) { mocap::WriteBvh(out, bvh); });
          },
          py::arg("trial"), py::arg("path"), "Writes bvh(trial) to path, atomically")
      .def(
          "joint_path",
          [](const Solution& s, const py::object& trial, const std::string& joint) {
            const mocap::Skeleton bvh = s.solution.TrialBvh(s.UsedTrial(trial));
            const int j = bvh.Find(joint);
            if (j < 0) throw py::key_error("no joint '" + joint + "'");
            py::array_t<double> path({static_cast<py::ssize_t>(bvh.num_frames), py::ssize_t{3}});
            auto out = path.mutable_unchecked<2>();
            for (size_t t = 0; t < bvh.num_frames; ++t) {
              const Eigen::Vector3d p = mocap::GlobalPoses(bvh, t)[static_cast<size_t>(j)].translation();
              for (int axis = 0; axis < 3; ++axis) out(static_cast<py::ssize_t>(t), axis) = p[axis];
            }
            return path;
          },
          py::arg("trial"), py::arg("joint"),
          "The joint's (a segment's origin's) place in every frame of a trial, frames x 3 in mm");

  m.def("read", &Read, py::arg("path"),
        "Reads a C3D, TRC, BVH (its joints' positions) or points2d file. Raises FormatError naming the file, "
        "the place and the reason.");
  m.def("solve", &Solve, py::arg("recordings"), py::arg("segments"),
        "Solves one skeleton from one recording or a session's list of them. segments: a dict {segment: "
        "[labels]}, a marker set's name ('cmu41', 'plugin-gait'), a segment map's path, or 'auto' (the "
        "segments found from the motion, as segments() finds them; the report's 'segments_found' holds "
        "them). Options: model "
        "(auto|rigid|spm), weights (default|joint|mi), root, view (auto|xy|xz|yz), threads, fit_motion, "
        "bootstrap_replicas. Raises SolveError (with .kind) when it cannot be solved.");
  m.def("segments", &Segments, py::arg("recordings"), py::arg("min_markers") = 3, py::arg("segments_count") = 0,
        py::arg("rigidity") = pipeline::SegmentFindingOptions{}.rigidity, py::arg("rigidity_mm") = 0.0,
        "Finds the rigid segments of one recording's markers, or of a session's list of recordings (the same "
        "markers), from their motion alone: no labels needed. Returns the dict `mocaptopo segments` writes: "
        "'segments' {S1: [labels], ...} (largest first; pass it to solve()), 'left_out' [{label, reason}] and "
        "'found' (the threshold, noise floor, each segment's spread). Raises SolveError (kind "
        "'too_little_motion') when fewer than two segments move against each other.");
  m.def("write_trc", [](const Recording& r, const std::string& path) { WriteRecording(r, path, false); },
        py::arg("recording"), py::arg("path"), "Writes a 3-D recording as TRC, atomically");
  m.def("write_c3d", [](const Recording& r, const std::string& path) { WriteRecording(r, path, true); },
        py::arg("recording"), py::arg("path"), "Writes a 3-D recording as C3D (float, Intel), atomically");
}
