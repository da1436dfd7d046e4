#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include <spdlog/spdlog.h>

#include "batch.h"
#include "commands.h"
#include "mocap_io/io_error.h"
#include "solve_options.h"

namespace app {
namespace {

struct BatchArgs {
  BatchOptions batch;
  SolveArgs solve;
  std::string shard;  // "I/N"
  bool merge = false;
  bool dry_run = false;
};

// `--dry-run`: each session and what a run would do with it, on stdout; nothing is written.
int RunDryRun(const BatchOptions& options) {
  std::vector<PlannedSession> planned;
  try {
    planned = PlanBatch(options);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  size_t trials = 0, solve = 0, reuse = 0, fail = 0;
  for (const PlannedSession& p : planned) {
    std::cout << p.session << ": " << p.trials << " trial" << (p.trials == 1 ? "" : "s") << ", map "
              << (p.map.empty() ? "none" : p.map) << ": would " << p.action << (p.reason.empty() ? "" : " (" + p.reason + ")")
              << "\n";
    trials += p.trials;
    solve += p.action == "solve";
    reuse += p.action == "reuse";
    fail += p.action == "fail";
  }
  std::cout << planned.size() << " sessions, " << trials << " trials: " << solve << " to solve, " << reuse
            << " to reuse, " << fail << " to fail; nothing was written\n";
  return kExitOk;
}

// "I/N" with 0 <= I < N; empty: not a shard.
std::optional<Shard> ParseShard(const std::string& text) {
  size_t index = 0, count = 0;
  int used = 0;
  if (std::sscanf(text.c_str(), "%zu/%zu%n", &index, &count, &used) != 2 || static_cast<size_t>(used) != text.size() ||
      count == 0 || index >= count || text[0] == '-') {
    return std::nullopt;
  }
  return Shard{index, count};
}

// SIGTERM (a time limit, scancel), SIGINT and SIGHUP stop the batch between writes, so that it
// leaves no half-written file, and end the process with 128 + the signal. The signals are taken
// by one thread with sigwait; every other thread has them blocked.
void StopOnSignals(BatchStop& stop) {
  static sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGHUP);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([&stop] {
    int signal = 0;
    if (sigwait(&signals, &signal) != 0) return;
    std::fprintf(stderr, "\n");
    spdlog::warn("stopping on signal {} ({}): no session starts, and the running ones are dropped once no file is "
                 "being written; run the same command again to resume",
                 signal, strsignal(signal));
    stop.Stop();
    spdlog::shutdown();
    std::_Exit(128 + signal);
  }).detach();
}

std::string Clock(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
  return text;
}

int RunMergeCommand(const BatchOptions& options) {
  std::vector<Shard> missing;
  BatchResult result;
  try {
    result = MergeShards(options, &missing);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  for (const Shard& shard : missing) {
    spdlog::error("shard {}/{} has no results ({}): run it again, then merge again", shard.index, shard.count,
                  ShardFile(options.output, shard));
  }
  size_t failed = 0;
  for (const auto& t : result.trials) failed += t.status == "failed";
  std::cout << result.sessions.size() << " sessions, " << result.trials.size() << " trials, " << failed
            << " failed; " << missing.size() << " shards missing -> " << options.output << "/summary.json\n";
  return result.AllDone() ? kExitOk : kExitSomeFailed;
}

int RunBatchCommand(BatchArgs& args) {
  BatchOptions& options = args.batch;
  if (args.merge) {
    if (!args.shard.empty()) {
      spdlog::error("--merge and --shard: merge once every shard has run, without --shard");
      return kExitUsage;
    }
    return RunMergeCommand(options);
  }
  if (!args.shard.empty()) {
    options.shard = ParseShard(args.shard);
    if (!options.shard) {
      spdlog::error("--shard {}: expected I/N with 0 <= I < N, as 0/3, 1/3, 2/3", args.shard);
      return kExitUsage;
    }
  }
  options.segments = args.solve.segments;
  options.markerset = args.solve.markerset;
  options.finding = args.solve.finding;
  options.solve = ToSolveOptions(args.solve);
  if (const std::string fault = options.solve.Validate(); !fault.empty()) {
    spdlog::error("{}", fault);
    return kExitUsage;
  }
  if (args.dry_run) return RunDryRun(options);
  static BatchStop stop;
  options.stop = &stop;
  StopOnSignals(stop);
  const auto started = std::chrono::steady_clock::now();
  // A live line on a terminal; a log line a session otherwise; nothing with -q.
  const bool live = isatty(STDERR_FILENO) && spdlog::should_log(spdlog::level::info);
  const auto progress = [&](const BatchProgress& p) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const double eta = p.bytes_done > 0 ? elapsed * static_cast<double>(p.bytes_total - p.bytes_done) /
                                              static_cast<double>(p.bytes_done)
                                        : 0.0;
    if (!p.last) {
      if (live) {
        std::fprintf(stderr, "sessions 0/%zu, trials 0/%zu", p.sessions_total, p.trials_total);
      } else {
        spdlog::info("{}: {} sessions, {} trials", options.root, p.sessions_total, p.trials_total);
      }
      return;
    }
    const SessionRow& s = *p.last;
    if (live) {
      std::fprintf(stderr, "\r\033[Ksessions %zu/%zu, trials %zu/%zu, %zu failed, %s elapsed, ETA %s",
                   p.sessions_done, p.sessions_total, p.trials_done, p.trials_total, p.failures,
                   Clock(elapsed).c_str(), Clock(eta).c_str());
      if (p.sessions_done == p.sessions_total) std::fprintf(stderr, "\n");
      if (s.status == "failed") std::fprintf(stderr, "\r\033[Ksession %s failed: %s\n", s.session.c_str(), s.error.c_str());
    } else if (s.status == "failed") {
      spdlog::error("[{}/{}] session {} failed: {}", p.sessions_done, p.sessions_total, s.session, s.error);
    } else {
      spdlog::info("[{}/{}] session {}: {} ({} trials, {} failed) in {:.1f} s; ETA {}", p.sessions_done,
                   p.sessions_total, s.session, s.status, s.trials, s.trials_failed, s.seconds, Clock(eta));
    }
  };
  BatchResult result;
  try {
    result = RunBatch(options, progress);
  } catch (const mocap::IoError& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  }
  size_t ok = 0, reused = 0, failed = 0;
  for (const auto& t : result.trials) {
    ok += t.status == "ok";
    reused += t.status == "reused";
    failed += t.status == "failed";
  }
  for (const auto& t : result.trials) {
    if (t.status == "failed") spdlog::error("{}/{}: {}", t.session, t.trial, t.error);
  }
  std::cout << result.sessions.size() << " sessions, " << result.trials.size() << " trials: " << ok << " solved, "
            << reused << " reused, " << failed << " failed -> "
            << (options.shard ? ShardFile(options.output, *options.shard) : options.output + "/summary.json") << "\n";
  return result.AllDone() ? kExitOk : kExitSomeFailed;
}

}  // namespace

void AddBatchCommand(CLI::App& cli, int* exit_code) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = cli.add_subcommand("batch", "Solve every capture session of an archive, resumably, on one machine or a cluster");
  cmd->footer("Solve every capture session of an archive. Every .c3d and .trc file under ROOT (any depth, "
      "extensions in any case) is a trial; the trials in one folder are a session (one marker "
      "placement), solved as one skeleton as 'skeleton' solves several inputs. A session's segment "
      "map is segments.json in its folder or the nearest folder above it inside ROOT, else "
      "--segments / --markerset (--segments auto: the segments found from the motion of the "
      "session's own trials, written into its skeleton.json as segments_found). OUT mirrors ROOT: OUT/<session>/skeleton.json, <trial>.bvh (the "
      "session's skeleton with that trial's motion), <trial>.json (its fit figures) and batch.log; "
      "OUT/summary.json and summary.csv list every trial with its status: ok (solved now), reused "
      "(unchanged since a run that solved it: same files, map, options and program version, "
      "outputs present) or failed (with the error; a trial that cannot be read or is too short or "
      "static fails alone and its session is solved from the rest). Every file is written "
      "atomically, so a run killed at any point and run again ends with the same outputs. Exit "
      "codes: 0 all ok or reused, 4 some trials or sessions failed (the rest are done), 1 nothing "
      "could run (ROOT unreadable, OUT unwritable), 2 a usage error; SIGTERM or SIGINT stops it between "
      "writes (no file half-written) with 128 + the signal, and a rerun resumes. On a cluster, --shard I/N "
      "solves one shard and --merge writes the summary from all of them (scripts/slurm/submit.sh)."
      "\n\nExamples:\n  mocaptopo batch archive/ -o solved/ --markerset cmu41 -j 8"
      "\n  mocaptopo batch unlabelled/ -o solved/ --segments auto");
  cmd->add_option("ROOT", args->batch.root, "The archive: a folder of session folders")->required();
  cmd->add_option("-o,--output", args->batch.output, "Folder for the outputs (created if needed)")->required();
  AddSegmentMapOptions(cmd, args->solve);
  cmd->add_option("-j,--jobs", args->batch.jobs,
                  "Threads in all (default: the cores): sessions run side by side and share them, so -j 1 is one "
                  "thread")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--per-trial", args->batch.per_trial,
                "Solve each trial alone (as 'skeleton' with one input) instead of each session, for comparison");
  cmd->add_flag("--force", args->batch.force, "Solve every session again, even those that could be reused");
  cmd->add_flag("--fail-fast", args->batch.fail_fast,
                "Stop at the first failure: sessions not yet started are listed as skipped");
  cmd->add_option("--shard", args->shard,
                  "I/N: solve only shard I (0-based) of N. Sessions are dealt longest first (by their headers' "
                  "frames) to the shard with the fewest frames, the same on every machine; the shard writes its "
                  "sessions' outputs and OUT/shards/I-of-N.json instead of the summary")
      ->type_name("I/N");
  CLI::Option* merge = cmd->add_flag("--merge", args->merge,
                "Write OUT/summary.json and summary.csv from the shards' results in OUT/shards, as one run would; "
                "the sessions of a shard with no results are failed, naming it (exit 4)");
  cmd->add_flag("--dry-run", args->dry_run,
                "List each session (with --shard, the shard's), its trials and map, and whether a run would solve "
                "it (and why), reuse it or fail it, without solving or writing anything; exit 0")
      ->excludes(merge);
  AddSolveOptions(cmd, args->solve);
  cmd->callback([args, exit_code] { *exit_code = RunBatchCommand(*args); });
}

}  // namespace app
