// Batch processing of an archive of capture sessions: every C3D and TRC file under a folder, one
// session a folder, each solved as one skeleton (pipeline::SolveSkeleton) with every trial's
// motion on it; resumable, crash-safe, parallel. `mocaptopo batch` is a thin caller of RunBatch.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <shared_mutex>
#include <string>
#include <vector>

#include "pipeline/segments_from_motion.h"
#include "pipeline/skeleton_solve.h"

namespace app {

// One of `count` shards of an archive (index 0-based): `batch --shard INDEX/COUNT`.
struct Shard {
  size_t index = 0, count = 1;
};

// Stops a running batch from another thread (a signal's) without a half-written output: no new
// session starts, and no output is written once Stop() has returned.
class BatchStop {
 public:
  bool Requested() const { return requested_; }
  // Waits until no session is writing, then holds the outputs: nothing more is written. For the
  // caller to exit after it.
  void Stop();
  // Held by the batch while a session writes its outputs; false when the batch is stopping (then
  // nothing may be written).
  std::optional<std::shared_lock<std::shared_mutex>> BeginWriting();

 private:
  std::atomic<bool> requested_{false};
  std::shared_mutex writing_;
};

struct BatchOptions {
  std::string root;    // the archive
  std::string output;  // mirrors root
  // The map of sessions that have no segments.json in their folder or above it inside root: a
  // map file ("auto": the segments found from the motion of each session's trials), or a built-in
  // marker set; neither: such a session fails alone.
  std::string segments, markerset;
  pipeline::SegmentFindingOptions finding;  // with segments == "auto"
  pipeline::SkeletonSolveOptions solve;  // `threads` is set by the batch from `jobs`
  int jobs = 0;            // threads in all, sessions and the threads inside them (0: the cores)
  bool per_trial = false;  // solve each trial alone instead of the session
  bool force = false;      // redo sessions that could be reused
  bool fail_fast = false;  // stop taking sessions after the first failure
  // Solve only this shard's sessions and write OUT/shards/I-of-N.json instead of the summary.
  std::optional<Shard> shard;
  BatchStop* stop = nullptr;  // where given, a way to stop the batch from another thread
};

struct TrialRow {
  std::string session, trial;
  std::string status;  // "ok", "reused" or "failed"
  std::string error;
  size_t frames = 0;
  double seconds = 0.0;  // reading it, and its share (by frames) of its session's solve
  double marker_rms_mm = std::numeric_limits<double>::quiet_NaN();  // where known
};

struct SessionRow {
  std::string session;  // its folder relative to root ("." for root itself)
  std::string status;   // "ok", "reused", "failed", or "skipped" (not run: --fail-fast)
  std::string error;
  size_t trials = 0, trials_failed = 0;
  double seconds = 0.0;
  std::vector<std::pair<std::string, std::string>> tree;  // (parent, child)
};

struct BatchProgress {
  size_t sessions_done = 0, sessions_total = 0, trials_done = 0, trials_total = 0, failures = 0;
  std::uintmax_t bytes_done = 0, bytes_total = 0;  // of the trial files: what the ETA follows
  const SessionRow* last = nullptr;  // the session just finished; none in the first call
};

struct BatchResult {
  std::vector<SessionRow> sessions;  // sorted by folder
  std::vector<TrialRow> trials;      // in the sessions' order
  // Every session and trial ok or reused: none failed or was skipped.
  bool AllDone() const;
};

// A session found under the root: its folder (relative), its trial files (sorted), the map file
// that applies to it (empty: none found), its size on disk and, once CountFrames has run, the
// frames its trials' headers declare.
struct SessionPlan {
  std::string folder;
  std::vector<std::string> trials;
  std::string map_file;
  std::uintmax_t bytes = 0;
  size_t frames = 0;
};

// Every session under `root`: folders holding .c3d or .trc files (any case), at any depth, sorted
// by path; folders under `skip` (the output, when it lies inside the root) are not searched.
// Throws mocap::IoError when root cannot be read.
std::vector<SessionPlan> FindSessions(const std::string& root, const std::string& skip = {});

// Runs the batch; `progress` is called once the sessions are found and then after each session
// (from the workers, one call at a time). Throws mocap::IoError when nothing can run: root unreadable, output unwritable.
BatchResult RunBatch(const BatchOptions& options, const std::function<void(const BatchProgress&)>& progress = {});

// Sets each session's frames from its trials' headers (a trial whose header cannot be read counts
// none): only what dealing shards needs, so a batch of one machine does not read them.
void CountFrames(std::vector<SessionPlan>& sessions);

// The sessions (indices into `sessions`, in their order) of each of `count` shards: dealt longest
// first (by frames; ties in path order), each to the shard with the fewest frames so far (the
// lowest-numbered on ties), so that the shards carry similar work and every machine deals alike.
std::vector<std::vector<size_t>> DealShards(const std::vector<SessionPlan>& sessions, size_t count);

// The file a shard writes its rows to: OUT/shards/I-of-N.json.
std::string ShardFile(const std::string& output, const Shard& shard);

// What `batch --merge` gives: the summary of a sharded run, built from OUT/shards/*-of-N.json (N
// read from the files there; the newest sharding where several are) and written to
// OUT/summary.json and summary.csv as one run would write them. The sessions of a shard with no
// results are failed, the error naming the shard; `missing` receives those shards. Throws
// mocap::IoError when ROOT cannot be read or OUT holds no shard results.
BatchResult MergeShards(const BatchOptions& options, std::vector<Shard>* missing = nullptr);

// What a run with these options would do with each session, without doing it (`batch
// --dry-run`): its folder, trials, the map it would take, and "solve" (why: never solved, changed
// since, --force), "reuse" or "fail" (why: no map, a map that cannot be read). Reads the trials'
// bytes for their resume keys, as a run does, and writes nothing. Throws mocap::IoError when
// ROOT cannot be read.
struct PlannedSession {
  std::string session, map, action, reason;
  size_t trials = 0;
};
std::vector<PlannedSession> PlanBatch(const BatchOptions& options);

// The trial rows as CSV: session,trial,status,error,frames,seconds,marker_rms_mm.
std::string TrialRowsCsv(const std::vector<TrialRow>& rows);

}  // namespace app
