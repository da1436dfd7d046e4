#include "batch.h"

#include <xxhash.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "mocap_io/atomic_file.h"
#include "mocap_io/bvh.h"
#include "mocap_io/io_error.h"
#include "mocap_io/recording_file.h"
#include "mocap_io/segment_map.h"
#include "found_segments.h"
#include "mocaptopo_version.h"
#include "session_files.h"
#include "skeleton_report.h"
#include "topology_json.h"

namespace app {
namespace fs = std::filesystem;
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// What a session's folder in the output holds besides its trials' files: names no trial may take.
const std::vector<std::string> kSessionFiles = {"skeleton", "batch"};
constexpr const char* kStateFile = "batch.json";  // written last: the session's outputs are whole

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

bool IsTrialFile(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".c3d" || ext == ".trc";
}

// XXH3 of a file's bytes, as 16 hex digits. Throws mocap::IoError.
std::string HashFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw mocap::IoError(path, "", "cannot open the file");
  XXH3_state_t* state = XXH3_createState();
  XXH3_64bits_reset(state);
  std::vector<char> buffer(1 << 20);
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    XXH3_64bits_update(state, buffer.data(), static_cast<size_t>(in.gcount()));
  }
  const bool failed = in.bad();
  const XXH64_hash_t hash = XXH3_64bits_digest(state);
  XXH3_freeState(state);
  if (failed) throw mocap::IoError(path, "", "cannot read the file");
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

std::string HashText(const std::string& text) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(XXH3_64bits(text.data(), text.size())));
  return hex;
}

// What a session's result depends on besides its files: the program and the options.
std::string OptionsText(const BatchOptions& o) {
  const pipeline::SkeletonSolveOptions& s = o.solve;
  std::ostringstream text;
  text << "mocaptopo " << MOCAPTOPO_VERSION << "; per_trial " << o.per_trial << "; model " << pipeline::ToString(s.model)
       << "; weights " << pipeline::ToString(s.weights) << "; root " << s.root << "; view " << static_cast<int>(s.view)
       << "; min_rotation " << s.min_rotation << "; min_frames " << s.joint_fit.min_frames << "; rotation_cap "
       << s.joint_fit.rotation_cap << "; huber " << s.joint_fit.huber_scale << "; mi "
       << topo::ToString(s.rigid_mi.method) << " " << s.rigid_mi.sampled.tolerance << " " << s.rigid_mi.sampled.exact_up_to
       << " " << s.rigid_mi.sampled.first << " " << s.rigid_mi.sampled.most << " " << s.rigid_mi.sampled.first_points
       << "; rigid_groups " << s.rigid_groups
       << " " << s.join_rigid_groups;
  return text.str();
}

// What --segments auto finds the segments with, for the resume key.
std::string FindingText(const pipeline::SegmentFindingOptions& f) {
  std::ostringstream text;
  text << "auto min_markers " << f.min_markers << " count " << f.segments_count << " rigidity " << f.rigidity << " mm "
       << f.rigidity_mm << " common " << f.min_common_frames;
  return text.str();
}

// WriteFileAtomically's temporaries are named ".NAME.tmpN", N decimal digits.
bool IsTemporaryName(const std::string& name) {
  const size_t tmp = name.rfind(".tmp");
  if (name.size() < 2 || name[0] != '.' || tmp == std::string::npos || tmp < 2 || tmp + 4 == name.size()) return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(tmp + 4), name.end(),
                     [](unsigned char c) { return std::isdigit(c); });
}

// Removes what an interrupted write left: WriteFileAtomically's temporaries, in `folder` and, with
// `recursive`, below it.
void RemoveTemporaries(const fs::path& folder, bool recursive) {
  std::error_code ec;
  std::vector<fs::path> stale;
  const auto consider = [&](const fs::directory_entry& entry) {
    if (entry.is_regular_file(ec) && IsTemporaryName(entry.path().filename().string())) stale.push_back(entry.path());
  };
  if (recursive) {
    for (auto it = fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied, ec);
         !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      consider(*it);
    }
  } else {
    for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
      consider(*it);
    }
  }
  for (const auto& p : stale) fs::remove(p, ec);
}

// Thrown inside a session when the batch is stopping before the session could write.
struct Stopped {};

struct SessionOutcome {
  SessionRow row;
  std::vector<TrialRow> trials;
};

nlohmann::json TreeJson(const std::vector<std::pair<std::string, std::string>>& tree) {
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& [parent, child] : tree) edges.push_back({parent, child});
  return edges;
}

nlohmann::json TrialRowJson(const TrialRow& t) {
  return {{"session", t.session}, {"trial", t.trial},   {"status", t.status},
          {"error", t.error},     {"frames", t.frames}, {"seconds", t.seconds},
          {"marker_rms_mm", JsonNumber(t.marker_rms_mm)}};
}

nlohmann::json SessionRowJson(const SessionRow& s) {
  return {{"session", s.session}, {"status", s.status}, {"error", s.error}, {"trials", s.trials},
          {"trials_failed", s.trials_failed}, {"seconds", s.seconds}, {"tree", TreeJson(s.tree)}};
}

// The rows back from their JSON (a state file, a shard's results).
SessionRow SessionRowFromJson(const nlohmann::json& s) {
  SessionRow row{s.at("session"), s.at("status"), s.at("error"), s.at("trials"), s.at("trials_failed"),
                 s.at("seconds"), {}};
  for (const auto& e : s.at("tree")) row.tree.emplace_back(e.at(0), e.at(1));
  return row;
}

TrialRow TrialRowFromJson(const nlohmann::json& t) {
  return {t.at("session"), t.at("trial"), t.at("status"), t.at("error"), t.at("frames"), t.at("seconds"),
          t.at("marker_rms_mm").is_null() ? kNaN : t.at("marker_rms_mm").get<double>()};
}


// The session's state file, if it says the session was solved with `key` and its outputs are
// all there.
std::optional<SessionOutcome> Reusable(const fs::path& folder, const std::string& key) {
  std::ifstream in(folder / kStateFile);
  if (!in) return std::nullopt;
  nlohmann::json state;
  try {
    state = nlohmann::json::parse(in);
    if (state.value("key", "") != key) return std::nullopt;
    for (const auto& name : state.at("outputs")) {
      if (!fs::is_regular_file(folder / name.get<std::string>())) return std::nullopt;
    }
    SessionOutcome outcome;
    outcome.row = SessionRowFromJson(state.at("session"));
    outcome.row.status = "reused";
    outcome.row.error.clear();
    outcome.row.seconds = 0.0;
    for (const auto& t : state.at("trials")) {
      TrialRow row = TrialRowFromJson(t);
      row.seconds = 0.0;
      if (row.status == "ok") row.status = "reused";
      outcome.trials.push_back(std::move(row));
    }
    return outcome;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // a state file of another version, or damaged: solve again
  }
}

std::vector<std::pair<std::string, std::string>> NamedTree(const topo::Topology& topology) {
  std::vector<std::pair<std::string, std::string>> tree;
  for (const auto& e : topology.edges) tree.emplace_back(topology.segments[e.parent], topology.segments[e.child]);
  return tree;
}

// Where a session's segment map comes from: the nearest segments.json, else --segments (a file, or
// "auto": found from the motion once the trials are read), else --markerset; else none.
struct MapSource {
  enum class Kind { kFile, kFound, kPreset, kNone };
  Kind kind;
  std::string name;  // the file or the preset
};

MapSource SessionMapSource(const BatchOptions& options, const SessionPlan& plan) {
  if (!plan.map_file.empty()) return {MapSource::Kind::kFile, plan.map_file};
  if (options.segments == "auto") return {MapSource::Kind::kFound, ""};
  if (!options.segments.empty()) return {MapSource::Kind::kFile, options.segments};
  if (!options.markerset.empty()) return {MapSource::Kind::kPreset, options.markerset};
  return {MapSource::Kind::kNone, ""};
}

constexpr const char* kNoMapReason = "no segments.json in its folder or above it, and no --segments or --markerset";

// A session's resume key: the program and options, the map, and every trial's name and content.
// A trial that cannot be read enters as unreadable, with its error in (*read_errors)[i]; a map
// that cannot be read throws mocap::IoError.
std::string SessionKey(const BatchOptions& options, const SessionPlan& plan, const std::vector<std::string>& names,
                       std::vector<std::string>* read_errors) {
  std::string key_text = OptionsText(options);
  const MapSource source = SessionMapSource(options, plan);
  switch (source.kind) {
    case MapSource::Kind::kFile: key_text += "; map " + HashFile(source.name); break;
    case MapSource::Kind::kFound: key_text += "; map " + FindingText(options.finding); break;
    case MapSource::Kind::kPreset: key_text += "; map preset " + source.name; break;
    case MapSource::Kind::kNone: key_text += "; no map"; break;
  }
  read_errors->assign(plan.trials.size(), "");
  for (size_t i = 0; i < plan.trials.size(); ++i) {
    try {
      key_text += "; " + names[i] + " " + HashFile(plan.trials[i]);
    } catch (const mocap::IoError& e) {
      (*read_errors)[i] = e.what();
      key_text += "; " + names[i] + " unreadable";
    }
  }
  return HashText(key_text);
}

class SessionRunner {
 public:
  SessionRunner(const BatchOptions& options, const SessionPlan& plan, int threads)
      : options_(options), plan_(plan), threads_(threads),
        out_(fs::path(options.output) / plan.folder) {}

  SessionOutcome Run() {
    const auto started = Clock::now();
    SessionOutcome outcome;
    outcome.row.session = plan_.folder;
    outcome.row.trials = plan_.trials.size();
    const std::vector<std::string> names = TrialNames(plan_.trials, kSessionFiles);
    std::vector<std::string> read_errors;
    std::string key;
    try {
      key = SessionKey(options_, plan_, names, &read_errors);
    } catch (const mocap::IoError& e) {
      return Failed(std::move(outcome), names, e.what(), started);
    }
    if (!options_.force) {
      if (auto reused = Reusable(out_, key)) return std::move(*reused);
    }
    Log("session " + plan_.folder + ": " + std::to_string(plan_.trials.size()) + " trials");
    const MapSource source = SessionMapSource(options_, plan_);
    mocap::SegmentMap map;
    try {
      switch (source.kind) {
        case MapSource::Kind::kFile:
          map = mocap::ReadSegmentMap(source.name);
          Log("segment map " + source.name);
          break;
        case MapSource::Kind::kFound: break;  // found once the trials are read
        case MapSource::Kind::kPreset: map = mocap::SegmentMapPreset(source.name); break;
        case MapSource::Kind::kNone:
          return Failed(std::move(outcome), names, std::string("no segment map: ") + kNoMapReason, started);
      }
    } catch (const std::exception& e) {
      return Failed(std::move(outcome), names, e.what(), started);
    }
    // The trials: each read alone; one that cannot be read fails alone.
    std::vector<pipeline::Trial> trials;
    std::vector<size_t> trial_plan;  // trials[k] is plan_.trials[trial_plan[k]]
    outcome.trials.resize(plan_.trials.size());
    for (size_t i = 0; i < plan_.trials.size(); ++i) {
      const auto read_started = Clock::now();
      TrialRow& row = outcome.trials[i];
      row = {plan_.folder, names[i], "failed", read_errors[i], 0, 0.0, kNaN};
      if (!read_errors[i].empty()) continue;
      try {
        std::vector<std::string> warnings;
        trials.push_back(ReadTrial(plan_.trials[i], &warnings));
        trials.back().name = names[i];
        trial_plan.push_back(i);
        row.frames = trials.back().recording.NumFrames();
        for (const auto& w : warnings) Log("warning: " + plan_.trials[i] + ": " + w);
        // What the reader noticed explains a trial left out later (a truncated file is short).
        if (!warnings.empty()) notes_[names[i]] = warnings.front();
      } catch (const mocap::IoError& e) {
        row.error = e.what();
      }
      row.seconds = Since(read_started);
    }
    for (const TrialRow& row : outcome.trials) {
      if (!row.error.empty()) Log("trial " + row.trial + " failed: " + row.error);
    }
    if (trials.empty()) return Failed(std::move(outcome), names, "no trial of the session could be read", started);
    if (source.kind == MapSource::Kind::kFound) {
      try {
        const pipeline::FoundSegments found = FindTrialSegments(trials, options_.finding);
        map = found.map;
        std::vector<std::string> inputs;
        for (const size_t i : trial_plan) inputs.push_back(plan_.trials[i]);
        found_json_ = nlohmann::json::parse(FoundSegmentsJson(found, options_.finding, inputs).dump());
        Log("segments found from the motion: " + std::to_string(map.segments.size()) + ", " +
            std::to_string(found.left_out.size()) + " markers left out");
      } catch (const pipeline::SolveError& e) {
        return Failed(std::move(outcome), names, std::string("--segments auto: ") + e.what(), started);
      }
    }
    pipeline::SkeletonSolveOptions solve = options_.solve;
    solve.threads = threads_;
    std::vector<std::string> outputs;
    try {
      fs::create_directories(out_);
      if (options_.per_trial) {
        SolveEachTrial(trials, trial_plan, map, solve, outcome, outputs);
      } else {
        SolveSession(trials, trial_plan, map, solve, outcome, outputs);
      }
      for (const TrialRow& row : outcome.trials) outcome.row.trials_failed += row.status == "failed";
      if (outcome.row.status.empty()) outcome.row.status = "ok";
      outcome.row.seconds = Since(started);
      if (outcome.row.status == "ok") {
        const auto writing = Writing();
        // The log, then the state file last: with it the session's outputs are whole.
        const std::string log = (out_ / "batch.log").string();
        mocap::WriteFileAtomically(log, [&](std::ostream& out) { out << log_; });
        outputs.push_back("batch.log");
        nlohmann::json trials_json = nlohmann::json::array();
        for (const auto& t : outcome.trials) trials_json.push_back(TrialRowJson(t));
        WriteJson((out_ / kStateFile).string(), {{"key", key},
                                                 {"outputs", outputs},
                                                 {"session", SessionRowJson(outcome.row)},
                                                 {"trials", trials_json}});
      }
    } catch (const mocap::IoError& e) {
      return Failed(std::move(outcome), names, e.what(), started);
    } catch (const fs::filesystem_error& e) {
      return Failed(std::move(outcome), names, e.what(), started);
    } catch (const Stopped&) {
      return Failed(std::move(outcome), names, "the batch was stopped before the session was written", started);
    }
    return outcome;
  }

 private:
  void Log(const std::string& line) { log_ += line + "\n"; }

  SessionOutcome Failed(SessionOutcome outcome, const std::vector<std::string>& names, const std::string& error,
                        Clock::time_point started) {
    outcome.row.status = "failed";
    outcome.row.error = error;
    outcome.row.seconds = Since(started);
    outcome.trials.resize(plan_.trials.size());
    for (size_t i = 0; i < plan_.trials.size(); ++i) {
      TrialRow& row = outcome.trials[i];
      row.session = plan_.folder;
      row.trial = names[i];
      // A trial already written fails with its session too: without the state file the next run
      // solves the session again.
      row.status = "failed";
      if (row.error.empty()) row.error = "session failed: " + error;
    }
    outcome.row.trials_failed = plan_.trials.size();
    return outcome;
  }

  // Held while the session writes; throws Stopped when the batch is stopping.
  std::shared_lock<std::shared_mutex> Writing() const {
    if (!options_.stop) return {};
    auto lock = options_.stop->BeginWriting();
    if (!lock) throw Stopped{};
    return std::move(*lock);
  }

  // The trial rows of one solution's trials, and its outputs written.
  void Record(const pipeline::SkeletonSolution& solution, const std::vector<size_t>& trial_plan, double solve_seconds,
              SessionOutcome& outcome, std::vector<std::string>& outputs, bool session_files) {
    const auto writing = Writing();
    size_t total_frames = 0;
    for (const auto& t : solution.trials) total_frames += t.frames;
    for (size_t k = 0; k < solution.trials.size(); ++k) {
      const pipeline::TrialResult& t = solution.trials[k];
      TrialRow& row = outcome.trials[trial_plan[k]];
      row.seconds += total_frames ? solve_seconds * static_cast<double>(t.frames) / static_cast<double>(total_frames) : 0.0;
      if (!t.rejected.empty()) {
        row.error = t.rejected;
        if (notes_.count(t.name)) row.error += " (reading it: " + notes_[t.name] + ")";
        Log("trial " + t.name + " left out: " + t.rejected);
        continue;
      }
      const nlohmann::json figures = TrialJson(solution, k);
      row.status = "ok";
      row.marker_rms_mm = figures["marker_rms_mm"].is_null() ? kNaN : figures["marker_rms_mm"].get<double>();
      const mocap::Skeleton bvh = solution.TrialBvh(k);
      mocap::WriteFileAtomically((out_ / (t.name + ".bvh")).string(), [&](std::ostream& out) { mocap::WriteBvh(out, bvh); });
      outputs.push_back(t.name + ".bvh");
      WriteJson((out_ / (t.name + ".json")).string(), session_files ? figures : Report(solution));
      outputs.push_back(t.name + ".json");
    }
    if (session_files) {
      WriteJson((out_ / "skeleton.json").string(), Report(solution));
      outputs.push_back("skeleton.json");
    }
  }

  void SolveSession(const std::vector<pipeline::Trial>& trials, const std::vector<size_t>& trial_plan,
                    const mocap::SegmentMap& map, const pipeline::SkeletonSolveOptions& solve, SessionOutcome& outcome,
                    std::vector<std::string>& outputs) {
    const auto started = Clock::now();
    try {
      const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton(trials, map, solve);
      const double seconds = Since(started);
      outcome.row.tree = NamedTree(solution.topology);
      Log("tree from " + std::to_string(solution.UsedTrials()) + " trials: " + TreeText(outcome.row.tree));
      for (size_t k = 0; k < solution.trials.size(); ++k) {
        const auto& trial = solution.trials[k];
        if (!trial.misfit.empty()) Log("warning: trial " + trial.name + ": " + trial.misfit);
        if (const std::string note = MissingSegmentsNote(solution, k); !note.empty()) Log("warning: " + note);
      }
      for (const auto& track : solution.tracks) {
        if (const std::string note = OutlierNote(track); !note.empty()) Log("warning: " + note);
      }
      Record(solution, trial_plan, seconds, outcome, outputs, true);
    } catch (const pipeline::SolveError& e) {
      outcome.row.status = "failed";
      outcome.row.error = e.what();
      for (const size_t i : trial_plan) outcome.trials[i].error = e.what();
      Log(std::string("session failed: ") + e.what());
    }
  }

  void SolveEachTrial(const std::vector<pipeline::Trial>& trials, const std::vector<size_t>& trial_plan,
                      const mocap::SegmentMap& map, const pipeline::SkeletonSolveOptions& solve,
                      SessionOutcome& outcome, std::vector<std::string>& outputs) {
    for (size_t k = 0; k < trials.size(); ++k) {
      const auto started = Clock::now();
      try {
        const pipeline::SkeletonSolution solution = pipeline::SolveSkeleton({trials[k]}, map, solve);
        Log("trial " + trials[k].name + ": " + TreeText(NamedTree(solution.topology)));
        Record(solution, {trial_plan[k]}, Since(started), outcome, outputs, false);
      } catch (const pipeline::SolveError& e) {
        outcome.trials[trial_plan[k]].error = e.what();
        Log("trial " + trials[k].name + " failed: " + e.what());
      }
    }
  }

  // The solution's report, with the segments found from the motion where they were.
  nlohmann::json Report(const pipeline::SkeletonSolution& solution) const {
    nlohmann::json report = SkeletonReport(solution);
    if (!found_json_.is_null()) report["segments_found"] = found_json_;
    return report;
  }

  static std::string TreeText(const std::vector<std::pair<std::string, std::string>>& tree) {
    std::string text;
    for (const auto& [parent, child] : tree) text += (text.empty() ? "" : ", ") + parent + "-" + child;
    return text;
  }

  const BatchOptions& options_;
  const SessionPlan& plan_;
  int threads_;
  fs::path out_;
  std::string log_;
  std::map<std::string, std::string> notes_;  // trial -> the reader's first warning
  nlohmann::json found_json_;  // with --segments auto: the map found and how
};

}  // namespace

bool BatchResult::AllDone() const {
  return std::all_of(sessions.begin(), sessions.end(), [](const auto& s) { return s.status == "ok" || s.status == "reused"; }) &&
         std::all_of(trials.begin(), trials.end(), [](const auto& t) { return t.status != "failed"; });
}

std::vector<SessionPlan> FindSessions(const std::string& root, const std::string& skip) {
  std::error_code ec;
  if (!fs::is_directory(root, ec)) throw mocap::IoError(root, "", "not a folder that can be read");
  const fs::path base = fs::canonical(root, ec);
  const fs::path skipped = skip.empty() ? fs::path() : fs::weakly_canonical(skip, ec);
  std::map<fs::path, std::vector<std::string>> by_folder;
  std::map<fs::path, std::uintmax_t> bytes;
  fs::recursive_directory_iterator it(base, fs::directory_options::skip_permission_denied, ec);
  if (ec) throw mocap::IoError(root, "", "cannot read the folder: " + ec.message());
  for (; it != fs::recursive_directory_iterator(); it.increment(ec)) {
    if (ec) throw mocap::IoError(root, "", "cannot read the folder: " + ec.message());
    if (!skipped.empty() && it->is_directory(ec) && it->path() == skipped) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(ec) || !IsTrialFile(it->path())) continue;
    by_folder[it->path().parent_path()].push_back(it->path().string());
    bytes[it->path().parent_path()] += it->file_size(ec);
  }
  std::vector<SessionPlan> sessions;
  for (auto& [folder, files] : by_folder) {
    SessionPlan plan;
    const fs::path relative = folder.lexically_relative(base);
    plan.folder = relative.empty() ? "." : relative.generic_string();
    std::sort(files.begin(), files.end());
    plan.trials = std::move(files);
    plan.bytes = bytes[folder];
    // The nearest segments.json, from the session's folder up to the root.
    for (fs::path up = folder;; up = up.parent_path()) {
      if (fs::is_regular_file(up / "segments.json", ec)) {
        plan.map_file = (up / "segments.json").string();
        break;
      }
      if (up == base || !up.has_parent_path() || up.parent_path() == up) break;
    }
    sessions.push_back(std::move(plan));
  }
  return sessions;
}

void BatchStop::Stop() {
  requested_ = true;
  writing_.lock();  // held until the process ends: no session writes after this
}

std::optional<std::shared_lock<std::shared_mutex>> BatchStop::BeginWriting() {
  if (requested_) return std::nullopt;
  std::shared_lock<std::shared_mutex> lock(writing_);
  if (requested_) return std::nullopt;
  return lock;
}

void CountFrames(std::vector<SessionPlan>& sessions) {
  for (SessionPlan& plan : sessions) {
    plan.frames = 0;
    for (const std::string& trial : plan.trials) {
      try {
        plan.frames += mocap::DeclaredFrames(trial);
      } catch (const mocap::IoError&) {
        // Counted as none: the trial fails quickly when its session is solved.
      }
    }
  }
}

std::vector<std::vector<size_t>> DealShards(const std::vector<SessionPlan>& sessions, size_t count) {
  std::vector<std::vector<size_t>> shards(std::max<size_t>(count, 1));
  std::vector<size_t> order(sessions.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return sessions[a].frames > sessions[b].frames; });
  std::vector<size_t> load(shards.size(), 0);
  for (const size_t i : order) {
    const size_t lightest = static_cast<size_t>(std::min_element(load.begin(), load.end()) - load.begin());
    shards[lightest].push_back(i);
    load[lightest] += sessions[i].frames;
  }
  for (auto& shard : shards) std::sort(shard.begin(), shard.end());
  return shards;
}

std::string ShardFile(const std::string& output, const Shard& shard) {
  return (fs::path(output) / "shards" / (std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".json"))
      .string();
}

namespace {

// {"sessions": [...], "trials": [...]}: what the summary and a shard's results hold.
nlohmann::json RowsJson(const BatchResult& result) {
  nlohmann::json sessions = nlohmann::json::array(), trials = nlohmann::json::array();
  for (const auto& s : result.sessions) sessions.push_back(SessionRowJson(s));
  for (const auto& t : result.trials) trials.push_back(TrialRowJson(t));
  return {{"sessions", sessions}, {"trials", trials}};
}

void WriteSummary(const std::string& output, const BatchResult& result) {
  WriteJson((fs::path(output) / "summary.json").string(), RowsJson(result));
  const std::string csv = TrialRowsCsv(result.trials);
  mocap::WriteFileAtomically((fs::path(output) / "summary.csv").string(), [&](std::ostream& out) { out << csv; });
}

}  // namespace

std::vector<PlannedSession> PlanBatch(const BatchOptions& options) {
  std::vector<SessionPlan> plans = FindSessions(options.root, options.output);
  if (options.shard) {
    CountFrames(plans);
    std::vector<SessionPlan> mine;
    for (const size_t i : DealShards(plans, options.shard->count).at(options.shard->index)) mine.push_back(plans[i]);
    plans = std::move(mine);
  }
  std::vector<PlannedSession> planned;
  for (const SessionPlan& plan : plans) {
    PlannedSession& p = planned.emplace_back();
    p.session = plan.folder;
    p.trials = plan.trials.size();
    const MapSource source = SessionMapSource(options, plan);
    switch (source.kind) {
      case MapSource::Kind::kFile: p.map = source.name; break;
      case MapSource::Kind::kFound: p.map = "found from the motion (--segments auto)"; break;
      case MapSource::Kind::kPreset: p.map = "the " + source.name + " marker set"; break;
      case MapSource::Kind::kNone:
        p.action = "fail";
        p.reason = kNoMapReason;
        continue;
    }
    std::vector<std::string> read_errors;
    std::string key;
    try {
      key = SessionKey(options, plan, TrialNames(plan.trials, kSessionFiles), &read_errors);
    } catch (const mocap::IoError& e) {
      p.action = "fail";
      p.reason = e.what();
      continue;
    }
    const fs::path out = fs::path(options.output) / plan.folder;
    p.action = !options.force && Reusable(out, key) ? "reuse" : "solve";
    if (p.action == "solve") {
      p.reason = options.force                         ? "--force"
                 : fs::is_regular_file(out / kStateFile) ? "changed since it was solved: its trials, map, options, "
                                                           "the program's version or an output"
                                                         : "not solved before";
    }
    const size_t unreadable = static_cast<size_t>(
        std::count_if(read_errors.begin(), read_errors.end(), [](const std::string& e) { return !e.empty(); }));
    if (unreadable > 0) p.reason += (p.reason.empty() ? "" : "; ") + std::to_string(unreadable) + " trial(s) unreadable";
  }
  return planned;
}

BatchResult RunBatch(const BatchOptions& options, const std::function<void(const BatchProgress&)>& progress) {
  // The output must be a folder we can write before anything runs.
  std::error_code ec;
  fs::create_directories(options.output, ec);
  if (ec || !fs::is_directory(options.output)) {
    throw mocap::IoError(options.output, "", "cannot create the output folder" + (ec ? ": " + ec.message() : ""));
  }
  const std::string results_file =
      options.shard ? ShardFile(options.output, *options.shard) : (fs::path(options.output) / "summary.json").string();
  if (options.shard) fs::create_directories(fs::path(results_file).parent_path(), ec);
  mocap::CheckWritable(results_file);
  std::vector<SessionPlan> all = FindSessions(options.root, options.output);
  std::vector<SessionPlan> plans;
  if (options.shard) {
    CountFrames(all);
    // Only this shard's sessions, and only their temporaries swept: other shards may be writing.
    const std::vector<std::vector<size_t>> dealt = DealShards(all, options.shard->count);
    for (const size_t i : dealt.at(options.shard->index)) plans.push_back(all[i]);
    for (const auto& plan : plans) RemoveTemporaries(fs::path(options.output) / plan.folder, false);
    RemoveTemporaries(fs::path(results_file).parent_path(), false);
  } else {
    plans = all;
    RemoveTemporaries(options.output, true);
  }

  const int jobs = options.jobs > 0 ? options.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  const int workers = std::max(1, std::min<int>(jobs, static_cast<int>(plans.size())));
  const int threads_each = std::max(1, jobs / workers);

  BatchResult result;
  std::vector<SessionOutcome> outcomes(plans.size());
  std::vector<bool> ran(plans.size(), false);
  BatchProgress status;
  status.sessions_total = plans.size();
  for (const auto& p : plans) {
    status.trials_total += p.trials.size();
    status.bytes_total += p.bytes;
  }
  std::mutex mutex;
  std::atomic<size_t> next{0};
  std::atomic<bool> stop{false};
  // Longest first, so that the last sessions to finish are short ones.
  std::vector<size_t> order(plans.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return plans[a].bytes > plans[b].bytes; });
  const auto stopping = [&] { return stop || (options.stop && options.stop->Requested()); };
  const auto work = [&] {
    while (!stopping()) {
      const size_t k = next++;
      if (k >= order.size()) break;
      const size_t i = order[k];
      SessionOutcome outcome = SessionRunner(options, plans[i], threads_each).Run();
      std::lock_guard<std::mutex> lock(mutex);
      const bool failed = outcome.row.status == "failed" || outcome.row.trials_failed > 0;
      outcomes[i] = std::move(outcome);
      ran[i] = true;
      ++status.sessions_done;
      status.trials_done += plans[i].trials.size();
      status.bytes_done += plans[i].bytes;
      status.failures += failed;
      status.last = &outcomes[i].row;
      if (failed && options.fail_fast) stop = true;
      if (progress) progress(status);
    }
  };
  if (progress) progress(status);  // what there is to do, before any of it
  std::vector<std::thread> pool;
  for (int w = 1; w < workers; ++w) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();

  for (size_t i = 0; i < plans.size(); ++i) {
    if (!ran[i]) {
      result.sessions.push_back({plans[i].folder, "skipped", "not run: --fail-fast stopped the batch",
                                 plans[i].trials.size(), 0, 0.0, {}});
      continue;
    }
    result.sessions.push_back(outcomes[i].row);
    for (auto& t : outcomes[i].trials) result.trials.push_back(std::move(t));
  }
  std::optional<std::shared_lock<std::shared_mutex>> writing;
  if (options.stop && !(writing = options.stop->BeginWriting())) return result;  // stopped: no results file
  if (options.shard) {
    size_t frames = 0;
    for (const auto& p : plans) frames += p.frames;
    nlohmann::json shard = RowsJson(result);
    shard["shard"] = options.shard->index;
    shard["of"] = options.shard->count;
    shard["frames"] = frames;
    WriteJson(results_file, shard);
  } else {
    WriteSummary(options.output, result);
  }
  return result;
}

BatchResult MergeShards(const BatchOptions& options, std::vector<Shard>* missing) {
  // The sharding: N from the files OUT/shards/I-of-N.json, the newest where there are several.
  const fs::path folder = fs::path(options.output) / "shards";
  std::error_code ec;
  size_t count = 0;
  fs::file_time_type newest{};
  for (auto it = fs::directory_iterator(folder, ec); !ec && it != fs::directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    size_t index = 0, of = 0;
    int used = 0;
    if (std::sscanf(name.c_str(), "%zu-of-%zu.json%n", &index, &of, &used) != 2 ||
        static_cast<size_t>(used) != name.size() || of == 0 || index >= of) {
      continue;
    }
    const auto time = it->last_write_time(ec);
    if (count == 0 || time > newest) {
      count = of;
      newest = time;
    }
  }
  if (count == 0) {
    throw mocap::IoError(folder.string(), "", "no shard results (I-of-N.json): run 'batch --shard I/N' first");
  }
  std::vector<SessionPlan> plans = FindSessions(options.root, options.output);
  CountFrames(plans);
  const auto dealt = DealShards(plans, count);
  std::vector<size_t> shard_of(plans.size());
  for (size_t k = 0; k < dealt.size(); ++k) {
    for (const size_t i : dealt[k]) shard_of[i] = k;
  }
  // Each shard's rows, by session.
  std::map<std::string, SessionRow> sessions;
  std::map<std::string, std::vector<TrialRow>> trials;
  std::vector<bool> present(count, false);
  for (size_t k = 0; k < count; ++k) {
    const std::string path = ShardFile(options.output, {k, count});
    std::ifstream in(path);
    if (!in) continue;
    try {
      const nlohmann::json shard = nlohmann::json::parse(in);
      for (const auto& s : shard.at("sessions")) {
        SessionRow row = SessionRowFromJson(s);
        sessions[row.session] = std::move(row);
      }
      for (const auto& t : shard.at("trials")) {
        TrialRow row = TrialRowFromJson(t);
        trials[row.session].push_back(std::move(row));
      }
      present[k] = true;
    } catch (const nlohmann::json::exception& e) {
      throw mocap::IoError(path, "", std::string("not a shard's results: ") + e.what());
    }
  }
  if (missing) {
    missing->clear();
    for (size_t k = 0; k < count; ++k) {
      if (!present[k]) missing->push_back({k, count});
    }
  }
  BatchResult result;
  for (size_t i = 0; i < plans.size(); ++i) {
    const SessionPlan& plan = plans[i];
    const auto found = sessions.find(plan.folder);
    if (found != sessions.end()) {
      result.sessions.push_back(found->second);
      for (auto& t : trials[plan.folder]) result.trials.push_back(std::move(t));
      continue;
    }
    const Shard shard{shard_of[i], count};
    const std::string error =
        present[shard.index]
            ? "not in the results of shard " + std::to_string(shard.index) + "/" + std::to_string(count) +
                  ": the archive changed after that shard ran; run it again"
            : "shard " + std::to_string(shard.index) + "/" + std::to_string(count) + " has no results (" +
                  ShardFile(options.output, shard) + "): run it again";
    result.sessions.push_back({plan.folder, "failed", error, plan.trials.size(), plan.trials.size(), 0.0, {}});
    for (const auto& name : TrialNames(plan.trials, kSessionFiles)) {
      result.trials.push_back({plan.folder, name, "failed", error, 0, 0.0, kNaN});
    }
  }
  WriteSummary(options.output, result);
  return result;
}

std::string TrialRowsCsv(const std::vector<TrialRow>& rows) {
  const auto field = [](const std::string& text) {
    if (text.find_first_of(",\"\n") == std::string::npos) return text;
    std::string quoted = "\"";
    for (const char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
  };
  std::ostringstream csv;
  csv << "session,trial,status,error,frames,seconds,marker_rms_mm\n";
  for (const auto& r : rows) {
    csv << field(r.session) << ',' << field(r.trial) << ',' << r.status << ',' << field(r.error) << ',' << r.frames
        << ',' << r.seconds << ',';
    if (std::isfinite(r.marker_rms_mm)) csv << r.marker_rms_mm;
    csv << '\n';
  }
  return csv.str();
}

}  // namespace app
