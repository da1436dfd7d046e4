// `mocaptopo batch` run as a user runs it: an archive of synthetic sessions, bad files among
// them, a run killed midway, a run with nothing changed.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../mocap_io/test_files.h"
#include "batch_archive.h"
#include "cli_run.h"

namespace {

namespace fs = std::filesystem;

using testing_batch::BatchSignalledAfterFirstSession;
using testing_batch::Files;
using testing_batch::FinishedSessions;
using testing_batch::MakeArchive;
using testing_batch::ReadJson;
using testing_batch::Untimed;
using testing_cli::Cli;
using testing_cli::CliRun;

std::map<std::string, std::string> Statuses(const nlohmann::json& summary) {
  std::map<std::string, std::string> statuses;
  for (const auto& t : summary["trials"]) statuses[t["session"].get<std::string>() + "/" + t["trial"].get<std::string>()] = t["status"];
  return statuses;
}

TEST(Batch, SolvesEverySessionAndWritesTheSummary) {
  testing_files::ScratchDir dir;
  MakeArchive(dir.path() / "archive", 2);
  const fs::path out = dir.path() / "out";
  const CliRun run = Cli("batch " + (dir.path() / "archive").string() + " -o " + out.string() + " -j 2");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  ASSERT_EQ(summary["sessions"].size(), 2u);
  ASSERT_EQ(summary["trials"].size(), 8u);
  for (const auto& t : summary["trials"]) {
    EXPECT_EQ(t["status"], "ok") << t;
    EXPECT_GT(t["frames"].get<int>(), 0);
    EXPECT_LT(t["marker_rms_mm"].get<double>(), 30.0);
    const fs::path session = out / t["session"].get<std::string>();
    EXPECT_TRUE(fs::is_regular_file(session / (t["trial"].get<std::string>() + ".bvh")));
    EXPECT_TRUE(fs::is_regular_file(session / (t["trial"].get<std::string>() + ".json")));
  }
  for (const auto& s : summary["sessions"]) {
    EXPECT_EQ(s["status"], "ok");
    EXPECT_EQ(s["tree"].size(), 14u);
    const nlohmann::json report = ReadJson(out / s["session"].get<std::string>() / "skeleton.json");
    EXPECT_EQ(report["trials"].size(), 4u);
    // Each trial says which recording it is: one of the session's own.
    for (const auto& t : report["trials"]) {
      const fs::path file = t.value("file", "");
      EXPECT_EQ(file.parent_path(), dir.path() / "archive" / s["session"].get<std::string>()) << t;
      EXPECT_EQ(file.stem(), t["name"].get<std::string>());
    }
    EXPECT_TRUE(fs::is_regular_file(out / s["session"].get<std::string>() / "batch.log"));
  }
  // The CSV has the same rows.
  std::ifstream csv(out / "summary.csv");
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "session,trial,status,error,frames,seconds,marker_rms_mm");
  int rows = 0;
  while (std::getline(csv, line)) rows += !line.empty();
  EXPECT_EQ(rows, 8);
}

// A truncated TRC and a file that is no C3D among good trials: both fail with their errors, the
// rest are done and their session is solved without them; exit 4.
TEST(Batch, BadTrialsFailAloneAndTheSessionIsSolvedWithoutThem) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive";
  MakeArchive(archive, 2);
  const fs::path session = archive / "subject1" / "session1";
  const std::string whole = testing_files::ReadAll((session / "wave.trc").string());
  std::ofstream(session / "truncated.trc") << whole.substr(0, whole.size() / 3);
  std::ofstream(session / "notes.C3D") << "this is a text file, not a C3D\n";
  const fs::path out = dir.path() / "out";
  const CliRun run = Cli("batch " + archive.string() + " -o " + out.string());
  EXPECT_EQ(run.exit_code, 4) << run.out;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  const auto statuses = Statuses(summary);
  EXPECT_EQ(statuses.at("subject1/session1/truncated"), "failed");
  for (const auto& t : summary["trials"]) {
    if (t["trial"] == "truncated") {
      EXPECT_NE(t["error"].get<std::string>().find("truncated"), std::string::npos) << t;
    }
  }
  EXPECT_EQ(statuses.at("subject1/session1/notes"), "failed");
  for (const auto& t : summary["trials"]) {
    if (t["status"] == "failed") {
      EXPECT_FALSE(t["error"].get<std::string>().empty());
      continue;
    }
    EXPECT_EQ(t["status"], "ok") << t;
  }
  EXPECT_EQ(statuses.size(), 10u);
  EXPECT_NE(run.out.find("notes.C3D"), std::string::npos) << run.out;
  const nlohmann::json report = ReadJson(out / "subject1/session1/skeleton.json");
  std::set<std::string> used;
  for (const auto& t : report["trials"]) used.insert(t["name"]);
  EXPECT_EQ(used.count("notes"), 0u);
  EXPECT_TRUE(fs::is_regular_file(out / "subject1/session1/wave.bvh"));
  EXPECT_FALSE(fs::exists(out / "subject1/session1/truncated.bvh"));
  EXPECT_FALSE(fs::exists(out / "subject1/session1/notes.bvh"));
}

// A trial with a spike (one sample a kilometre off): the session's tree is the clean one's, and
// the session's log and report say which segment's samples were left out.
TEST(Batch, ASpikedSampleIsLeftOutAndSaidSo) {
  testing_files::ScratchDir dir;
  MakeArchive(dir.path() / "archive", 1);
  const fs::path out = dir.path() / "out";
  const std::string command = "batch " + (dir.path() / "archive").string() + " -o " + out.string() + " --force";
  ASSERT_EQ(Cli(command).exit_code, 0);
  const nlohmann::json clean = ReadJson(out / "summary.json");
  // Frame 50 of the wave: its first marker's x, a kilometre on.
  const fs::path trial = dir.path() / "archive/subject1/session1/wave.trc";
  std::istringstream in(testing_files::ReadAll(trial.string()));
  std::string text, line;
  for (int row = 0; std::getline(in, line); ++row) {
    if (row == 5 + 50) {
      std::vector<std::string> cells;
      std::istringstream split(line);
      for (std::string cell; std::getline(split, cell, '\t');) cells.push_back(cell);
      cells.at(2) = std::to_string(std::stod(cells.at(2)) + 1e6);
      line.clear();
      for (size_t c = 0; c < cells.size(); ++c) line += (c ? "\t" : "") + cells[c];
    }
    text += line + "\n";
  }
  std::ofstream(trial) << text;
  ASSERT_EQ(Cli(command).exit_code, 0);
  const nlohmann::json spiked = ReadJson(out / "summary.json");
  EXPECT_EQ(spiked["sessions"][0]["tree"], clean["sessions"][0]["tree"]);
  size_t outlying = 0;
  const nlohmann::json report = ReadJson(out / "subject1/session1/skeleton.json");
  for (const auto& fit : report["segment_fits"]) outlying += fit["outlying_samples"].get<size_t>();
  EXPECT_EQ(outlying, 1u);
  const std::string log = testing_files::ReadAll((out / "subject1/session1/batch.log").string());
  EXPECT_NE(log.find("1 marker samples lie far"), std::string::npos) << log;
  // One sample of 9 000 does not make the trial another subject's, nor its figures its own.
  EXPECT_EQ(log.find("same subject"), std::string::npos) << log;
  const auto wave_rms = [](const nlohmann::json& summary) {
    for (const auto& row : summary["trials"]) {
      if (row["trial"] == "wave") return row["marker_rms_mm"].get<double>();
    }
    return -1.0;
  };
  EXPECT_GT(wave_rms(clean), 0.0);
  EXPECT_NEAR(wave_rms(spiked), wave_rms(clean), 0.05 * wave_rms(clean));
}

// A trial whose thorax markers are labelled otherwise: the session is solved from the others'
// thorax, and the log and report say which segment the trial lacks and which labels it has
// instead.
TEST(Batch, ATrialLabelledOtherwiseIsSaidSo) {
  testing_files::ScratchDir dir;
  MakeArchive(dir.path() / "archive", 1);
  const fs::path trial = dir.path() / "archive/subject1/session1/wave.trc";
  std::string text = testing_files::ReadAll(trial.string());
  for (size_t at; (at = text.find("Thorax_M")) != std::string::npos;) text.replace(at, 8, "TH_M");
  std::ofstream(trial) << text;
  const fs::path out = dir.path() / "out";
  ASSERT_EQ(Cli("batch " + (dir.path() / "archive").string() + " -o " + out.string()).exit_code, 0);
  const std::string log = testing_files::ReadAll((out / "subject1/session1/batch.log").string());
  EXPECT_NE(log.find("trial wave has no marker of Thorax, which the session's other trials have; its labels in no "
                     "segment: TH_M1, TH_M2, TH_M3, TH_M4"),
            std::string::npos)
      << log;
  EXPECT_EQ(log.find("trial reach has no marker"), std::string::npos) << log;
  const nlohmann::json report = ReadJson(out / "subject1/session1/skeleton.json");
  for (const auto& t : report["trials"]) {
    EXPECT_EQ(t.contains("labels_in_no_segment"), t["name"] == "wave") << t;
    EXPECT_EQ(t["segments"]["Thorax"]["fit_rms_mm"].is_null(), t["name"] == "wave") << t;
  }
}

TEST(Batch, ASecondRunReusesAndAChangedTrialRedoesOnlyItsSession) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive", out = dir.path() / "out";
  MakeArchive(archive, 2);
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string()).exit_code, 0);
  const auto first = Files(out);
  // What a killed write leaves is swept; other files of the user's are left alone.
  std::ofstream(out / "subject1/session1/.wave.bvh.tmp4242") << "half a file";
  std::ofstream(out / ".notes.tmp") << "mine";
  const CliRun again = Cli("-q batch " + archive.string() + " -o " + out.string());
  EXPECT_FALSE(fs::exists(out / "subject1/session1/.wave.bvh.tmp4242"));
  ASSERT_TRUE(fs::exists(out / ".notes.tmp"));
  fs::remove(out / ".notes.tmp");
  ASSERT_EQ(again.exit_code, 0) << again.out;
  for (const auto& [trial, status] : Statuses(ReadJson(out / "summary.json"))) EXPECT_EQ(status, "reused") << trial;
  EXPECT_EQ(Files(out), first);
  // A trial's file changes: its session is solved again, the other reused.
  const fs::path changed = archive / "subject2" / "session1" / "rom.trc";
  std::ofstream(changed, std::ios::app) << "\n";  // the same frames, another file
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string()).exit_code, 0);
  for (const auto& [trial, status] : Statuses(ReadJson(out / "summary.json"))) {
    EXPECT_EQ(status, trial.rfind("subject2/", 0) == 0 ? "ok" : "reused") << trial;
  }
  // Other options, or --force, solve everything again.
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string() + " --weights mi").exit_code, 0);
  for (const auto& [trial, status] : Statuses(ReadJson(out / "summary.json"))) EXPECT_EQ(status, "ok") << trial;
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string() + " --weights mi --force").exit_code, 0);
  for (const auto& [trial, status] : Statuses(ReadJson(out / "summary.json"))) EXPECT_EQ(status, "ok") << trial;
}

// --dry-run says what a run would do with each session, as the run then does it, and writes
// nothing.
TEST(Batch, ADryRunSaysWhatARunWouldDoAndWritesNothing) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive", out = dir.path() / "out";
  MakeArchive(archive, 2);
  fs::create_directories(archive / "nomap");
  fs::copy_file(archive / "subject1/session1/rom.trc", archive / "nomap/rom.trc");
  const std::string batch = "batch " + archive.string() + " -o " + out.string();
  CliRun plan = Cli(batch + " --dry-run");
  ASSERT_EQ(plan.exit_code, 0) << plan.out;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(plan.out.find("nomap: 1 trial, map none: would fail (no segments.json"), std::string::npos) << plan.out;
  EXPECT_NE(plan.out.find("subject1/session1: 4 trials, map " + (archive / "subject1/session1/segments.json").string() +
                          ": would solve (not solved before)"),
            std::string::npos)
      << plan.out;
  EXPECT_NE(plan.out.find("3 sessions, 9 trials: 2 to solve, 0 to reuse, 1 to fail; nothing was written"),
            std::string::npos)
      << plan.out;
  // After a run: reuse; a changed trial: its session again; --force: everything.
  ASSERT_EQ(Cli("-q " + batch).exit_code, 4);  // nomap fails
  const auto solved = Files(out);
  plan = Cli(batch + " --dry-run");
  EXPECT_NE(plan.out.find("3 sessions, 9 trials: 0 to solve, 2 to reuse, 1 to fail"), std::string::npos) << plan.out;
  std::ofstream(archive / "subject2/session1/rom.trc", std::ios::app) << "\n";
  plan = Cli(batch + " --dry-run");
  EXPECT_NE(plan.out.find("subject1/session1: 4 trials, map " + (archive / "subject1/session1/segments.json").string() +
                          ": would reuse"),
            std::string::npos)
      << plan.out;
  EXPECT_NE(plan.out.find("subject2/session1: 4 trials, map " + (archive / "subject2/session1/segments.json").string() +
                          ": would solve (changed since it was solved"),
            std::string::npos)
      << plan.out;
  EXPECT_NE(Cli(batch + " --dry-run --force").out.find("2 to solve, 0 to reuse, 1 to fail"), std::string::npos);
  EXPECT_EQ(Files(out), solved);
  // And the run does what the plan said.
  ASSERT_EQ(Cli("-q " + batch).exit_code, 4);
  for (const auto& [trial, status] : Statuses(ReadJson(out / "summary.json"))) {
    if (trial.rfind("nomap/", 0) == 0) continue;
    EXPECT_EQ(status, trial.rfind("subject2/", 0) == 0 ? "ok" : "reused") << trial;
  }
  EXPECT_EQ(Cli(batch + " --dry-run --merge").exit_code, 2);
}

// SIGKILL in the middle of a run: the rerun ends with the files an uninterrupted run writes, the
// sessions finished before the kill reused, and no temporary file left anywhere.
TEST(Batch, AKilledRunResumesToTheSameOutputs) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive", out = dir.path() / "out", reference = dir.path() / "reference";
  MakeArchive(archive, 4, 300);
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + reference.string() + " -j 1").exit_code, 0);

  // Killed once a session is whole and before the last is.
  const int status = BatchSignalledAfterFirstSession(archive, out, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch ended before it could be killed";
  const int done_before = FinishedSessions(out);
  ASSERT_GE(done_before, 1);
  ASSERT_LT(done_before, 4) << "killed too late to test a resume";

  const CliRun resumed = Cli("-q batch " + archive.string() + " -o " + out.string() + " -j 1");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_EQ(Files(out), Files(reference));
  int reused = 0;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  for (const auto& s : summary["sessions"]) reused += s["status"] == "reused";
  EXPECT_EQ(reused, done_before);
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

// Every shard run, then --merge: the same summary and session files as one run; shards/ besides.
TEST(Batch, ShardsMergedGiveWhatOneRunGives) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive", out = dir.path() / "out", reference = dir.path() / "reference";
  MakeArchive(archive, 4);
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + reference.string() + " -j 2").exit_code, 0);
  size_t sessions = 0, frames = 0;
  for (int i = 0; i < 3; ++i) {
    const CliRun run = Cli("batch " + archive.string() + " -o " + out.string() + " -j 1 --shard " +
                           std::to_string(i) + "/3");
    ASSERT_EQ(run.exit_code, 0) << run.out;
    EXPECT_FALSE(fs::exists(out / "summary.json")) << "a shard wrote the summary";
    const nlohmann::json shard = ReadJson(out / "shards" / (std::to_string(i) + "-of-3.json"));
    EXPECT_EQ(shard["shard"], i);
    EXPECT_EQ(shard["of"], 3);
    sessions += shard["sessions"].size();
    frames += shard["frames"].get<size_t>();
  }
  EXPECT_EQ(sessions, 4u);
  size_t read = 0;  // the frames the trials hold, as one run read them
  const nlohmann::json one_run = ReadJson(reference / "summary.json");
  for (const auto& t : one_run["trials"]) read += t["frames"].get<size_t>();
  EXPECT_EQ(frames, read);  // what the headers declare
  const CliRun merged = Cli("batch " + archive.string() + " -o " + out.string() + " --merge");
  ASSERT_EQ(merged.exit_code, 0) << merged.out;
  EXPECT_EQ(Untimed(ReadJson(out / "summary.json")), Untimed(ReadJson(reference / "summary.json")));
  EXPECT_EQ(Files(out, {"shards"}), Files(reference));
  // A second sharded run reuses its sessions, as one run would.
  const CliRun again = Cli("batch " + archive.string() + " -o " + out.string() + " --shard 1/3");
  ASSERT_EQ(again.exit_code, 0) << again.out;
  const nlohmann::json shard = ReadJson(out / "shards" / "1-of-3.json");
  ASSERT_FALSE(shard["trials"].empty());
  for (const auto& t : shard["trials"]) EXPECT_EQ(t["status"], "reused");
}

// A shard that never ran: --merge lists its sessions as failed, naming the shard, and exits 4;
// --merge with no shard results at all, and a malformed --shard, are errors.
TEST(Batch, MergeNamesTheMissingShard) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive", out = dir.path() / "out";
  MakeArchive(archive, 3);
  const CliRun none = Cli("batch " + archive.string() + " -o " + out.string() + " --merge");
  EXPECT_EQ(none.exit_code, 1) << none.out;
  EXPECT_NE(none.out.find("no shard results"), std::string::npos) << none.out;
  for (const char* bad : {"3/3", "1", "-1/3", "1/0", "a/b", "1/3x"}) {
    const CliRun run = Cli("batch " + archive.string() + " -o " + out.string() + " --shard " + bad);
    EXPECT_EQ(run.exit_code, 2) << bad << ": " << run.out;
  }
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string() + " --shard 0/3").exit_code, 0);
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string() + " --shard 2/3").exit_code, 0);
  const CliRun merged = Cli("batch " + archive.string() + " -o " + out.string() + " --merge");
  EXPECT_EQ(merged.exit_code, 4) << merged.out;
  EXPECT_NE(merged.out.find("shard 1/3 has no results"), std::string::npos) << merged.out;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  ASSERT_EQ(summary["sessions"].size(), 3u);
  int failed = 0;
  for (const auto& s : summary["sessions"]) {
    if (s["status"] != "failed") continue;
    ++failed;
    EXPECT_NE(s["error"].get<std::string>().find("shard 1/3"), std::string::npos) << s;
  }
  EXPECT_EQ(failed, 1);
  for (const auto& t : summary["trials"]) EXPECT_NE(t["trial"], "") << t;
  // The shard run at last, and the merge is whole.
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string() + " --shard 1/3").exit_code, 0);
  EXPECT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string() + " --merge").exit_code, 0);
}

// SIGTERM (a time limit, scancel) stops the batch between writes: exit 128 + 15, no temporary
// and no session without its state file's outputs; the rerun resumes to the uninterrupted files.
TEST(Batch, SigtermStopsBetweenWritesAndTheRerunResumes) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive", out = dir.path() / "out", reference = dir.path() / "reference";
  MakeArchive(archive, 4, 300);
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + reference.string() + " -j 1").exit_code, 0);
  const int status = BatchSignalledAfterFirstSession(archive, out, SIGTERM);
  ASSERT_TRUE(WIFEXITED(status));
  if (WEXITSTATUS(status) == 0) GTEST_SKIP() << "the batch ended before the signal came";
  EXPECT_EQ(WEXITSTATUS(status), 128 + SIGTERM);
  EXPECT_FALSE(fs::exists(out / "summary.json")) << "a stopped batch wrote a summary of what it did not do";
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
    if (e.path().filename() != "batch.json") continue;
    const nlohmann::json state = ReadJson(e.path());
    for (const auto& name : state["outputs"]) {
      EXPECT_TRUE(fs::is_regular_file(e.path().parent_path() / name.get<std::string>())) << name;
    }
  }
  const int done_before = FinishedSessions(out);
  const CliRun resumed = Cli("-q batch " + archive.string() + " -o " + out.string() + " -j 1");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  EXPECT_EQ(Files(out), Files(reference));
  int reused = 0;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  for (const auto& s : summary["sessions"]) reused += s["status"] == "reused";
  EXPECT_EQ(reused, done_before);
}

// Where a session's map comes from, and what happens without one; --per-trial and --fail-fast.
TEST(Batch, MapsOptionsAndExitCodes) {
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive";
  MakeArchive(archive, 2);
  // subject1's map moves up one folder (still found); subject2 has none.
  fs::rename(archive / "subject1/session1/segments.json", archive / "subject1/segments.json");
  fs::rename(archive / "subject2/session1/segments.json", dir.path() / "map.json");
  const fs::path out = dir.path() / "out";
  const CliRun run = Cli("batch " + archive.string() + " -o " + out.string());
  EXPECT_EQ(run.exit_code, 4) << run.out;
  const nlohmann::json summary = ReadJson(out / "summary.json");
  for (const auto& s : summary["sessions"]) {
    if (s["session"] == "subject1/session1") {
      EXPECT_EQ(s["status"], "ok");
    } else {
      EXPECT_EQ(s["status"], "failed");
      EXPECT_NE(s["error"].get<std::string>().find("no segment map"), std::string::npos) << s;
    }
  }
  // With --segments the second is solved too; --per-trial solves each trial alone.
  EXPECT_EQ(Cli("-q batch " + archive.string() + " -o " + out.string() + " --segments " + (dir.path() / "map.json").string())
                .exit_code,
            0);
  const fs::path per_trial = dir.path() / "per-trial";
  ASSERT_EQ(Cli("-q batch " + archive.string() + " -o " + per_trial.string() + " --per-trial --segments " +
                (dir.path() / "map.json").string())
                .exit_code,
            0);
  EXPECT_FALSE(fs::exists(per_trial / "subject1/session1/skeleton.json"));
  const nlohmann::json alone = ReadJson(per_trial / "subject1/session1/reach.json");
  EXPECT_EQ(alone["trials"].size(), 1u);
  // --fail-fast: the first failure stops the batch; what did not start is skipped.
  const CliRun fast = Cli("batch " + archive.string() + " -o " + (dir.path() / "fast").string() + " -j 1 --fail-fast");
  EXPECT_EQ(fast.exit_code, 4) << fast.out;
  // Nothing to run: a root that is not there, an output that cannot be made.
  EXPECT_EQ(Cli("batch " + (dir.path() / "nowhere").string() + " -o " + out.string()).exit_code, 1);
  std::ofstream(dir.path() / "a-file") << "x";
  EXPECT_EQ(Cli("batch " + archive.string() + " -o " + (dir.path() / "a-file" / "out").string()).exit_code, 1);
  EXPECT_EQ(Cli("batch " + archive.string()).exit_code, 2);
  EXPECT_NE(Cli("batch --help").out.find("Exit codes"), std::string::npos);
}

// skeleton with several inputs: the session's folder of outputs.
TEST(CliSkeletonSession, SeveralInputsAreOneSession) {
  testing_files::ScratchDir dir;
  const fs::path session = dir.path() / "s";
  ASSERT_EQ(Cli("-q synth session --seed 6 --frames 200 -o " + session.string()).exit_code, 0);
  const fs::path out = dir.path() / "out";
  std::string inputs;
  std::vector<std::string> files;
  for (const char* t : {"rom", "reach", "wave", "steps"}) files.push_back((session / (std::string(t) + ".trc")).string());
  // A second trial of one name, from another folder: its outputs get a name of their own, and
  // the report says which file each trial is.
  fs::create_directories(dir.path() / "again");
  fs::copy_file(session / "wave.trc", dir.path() / "again" / "wave.trc");
  files.push_back((dir.path() / "again" / "wave.trc").string());
  for (const std::string& f : files) inputs += " " + f;
  const CliRun run = Cli("-q skeleton" + inputs + " --segments " + (session / "segments.json").string() + " -o " + out.string());
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json report = ReadJson(out / "skeleton.json");
  ASSERT_EQ(report["trials"].size(), 5u);
  EXPECT_EQ(report["trials"][4]["name"], "wave_2");
  for (size_t i = 0; i < files.size(); ++i) EXPECT_EQ(report["trials"][i]["file"], files[i]);
  for (const auto& t : report["trials"]) {
    EXPECT_EQ(t["status"], "used");
    EXPECT_TRUE(fs::is_regular_file(out / (t["name"].get<std::string>() + ".bvh")));
    EXPECT_LT(t["marker_rms_mm"].get<double>(), 30.0);
    EXPECT_EQ(t["segments"].size(), 15u);
  }
  const CliRun eval = Cli("eval " + (out / "skeleton.json").string() + " " + (session / "truth.json").string());
  EXPECT_NE(eval.out.find("14 / 14"), std::string::npos) << eval.out;
  for (const auto& e : report["edges"]) {
    // The motion fit moves each joint off where its parent's own fit puts it, by a few mm.
    EXPECT_GT(e["bone_deviation_rms_mm"].get<double>(), 0.1) << e;
    EXPECT_LT(e["bone_deviation_rms_mm"].get<double>(), 30.0) << e;
    EXPECT_TRUE(e["alternatives"].is_array()) << e;
    EXPECT_TRUE(e["undetermined"].is_boolean()) << e;
    EXPECT_FALSE(e["rigid"].get<bool>()) << e;
  }
  // A standing trial alone: its still legs are one rigid body and their edges flagged, in the log
  // and the report.
  const CliRun standing = Cli("-v skeleton " + (session / "reach.trc").string() + " --segments " +
                              (session / "segments.json").string() + " -o " + (dir.path() / "reach.bvh").string() +
                              " --json " + (dir.path() / "reach.json").string());
  ASSERT_EQ(standing.exit_code, 0) << standing.out;
  EXPECT_NE(standing.out.find("bootstrap replicas: 105 of 105 pairs resampled"), std::string::npos) << standing.out;
  // Each step of the solve says when it begins, in order: over a long recording each takes seconds.
  // (The resampled pairs have a line each at -v; at info only when they take seconds.)
  size_t at = 0;
  for (const std::string step : {"fitting 15 segments' rigid poses over", "weighing 105 pairs of segments (joint weights)",
                                 "bootstrap replicas: ", "locating the tree's 14 joints",
                                 "fitting the skeleton's motion to the markers"}) {
    const size_t found = standing.out.find(step, at);
    ASSERT_NE(found, std::string::npos) << step << " after " << at << ":\n" << standing.out;
    at = found;
  }
  EXPECT_NE(standing.out.find("Pelvis, Thigh_L, Shank_L, Foot_L, Thigh_R, Shank_R, Foot_R do not move against each other"),
            std::string::npos)
      << standing.out;
  int undetermined = 0, rigid = 0;
  const nlohmann::json alone = ReadJson(dir.path() / "reach.json");
  for (const auto& e : alone["edges"]) {
    undetermined += e["undetermined"].get<bool>();
    rigid += e["rigid"].get<bool>();
  }
  EXPECT_GE(undetermined, 3);
  EXPECT_EQ(rigid, 6);  // the 7 still segments' edges among themselves
  EXPECT_EQ(alone["rigid_groups"],
            nlohmann::json::parse(R"([["Pelvis", "Thigh_L", "Shank_L", "Foot_L", "Thigh_R", "Shank_R", "Foot_R"]])"));
  EXPECT_EQ(report["rigid_groups"], nlohmann::json::array());  // the session moves every joint
  // A session cannot go to one BVH file, nor have a glTF.
  std::ofstream(dir.path() / "file.bvh") << "x";
  EXPECT_EQ(Cli("-q skeleton" + inputs + " --segments " + (session / "segments.json").string() + " -o " +
                (dir.path() / "file.bvh").string())
                .exit_code,
            1);
  // Nor make a folder named like a BVH file.
  const CliRun named_as_file = Cli("-q skeleton" + inputs + " --segments " + (session / "segments.json").string() +
                                   " -o " + (dir.path() / "new.BVH").string());
  EXPECT_EQ(named_as_file.exit_code, 2);
  EXPECT_NE(named_as_file.out.find("several inputs are one session, written as a folder"), std::string::npos)
      << named_as_file.out;
  EXPECT_FALSE(fs::exists(dir.path() / "new.BVH"));
  EXPECT_EQ(Cli("-q skeleton" + inputs + " --segments " + (session / "segments.json").string() + " -o " +
                (dir.path() / "o2").string() + " --gltf " + (dir.path() / "x.glb").string())
                .exit_code,
            2);
}

}  // namespace
