// Archives of synthetic sessions for the batch tests, and what to compare of a batch's outputs.
#pragma once

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <thread>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../mocap_io/test_files.h"
#include "cli_run.h"

extern "C" char** environ;

namespace testing_batch {

namespace fs = std::filesystem;

inline nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(testing_files::ReadAll(path.string())); }

// An archive of `sessions` synthetic sessions (short trials), as subject folders.
inline void MakeArchive(const fs::path& root, int sessions, int frames = 150) {
  for (int s = 1; s <= sessions; ++s) {
    const fs::path folder = root / ("subject" + std::to_string(s)) / "session1";
    const testing_cli::CliRun run = testing_cli::Cli("-q synth session --seed " + std::to_string(s) + " --frames " +
                                                     std::to_string(frames) + " -o " + folder.string());
    ASSERT_EQ(run.exit_code, 0) << run.out;
  }
}

// Every file under a folder, relative, with its bytes; the bytes of the files that hold timings
// left out, and the files under the folders `leave_out` (relative) left out.
inline std::map<std::string, std::string> Files(const fs::path& root, const std::vector<std::string>& leave_out = {}) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    const std::string relative = entry.path().lexically_relative(root).generic_string();
    bool left_out = false;
    for (const auto& folder : leave_out) left_out |= relative.rfind(folder + "/", 0) == 0;
    if (left_out) continue;
    const bool timed = name == "summary.json" || name == "summary.csv" || name == "batch.json" || name == "batch.log";
    files[relative] = timed ? "" : testing_files::ReadAll(entry.path().string());
  }
  return files;
}

// Sessions whose state file (batch.json, a session's last file) is written under `out`.
inline int FinishedSessions(const fs::path& out) {
  int n = 0;
  if (!fs::exists(out)) return 0;
  for (const auto& e : fs::recursive_directory_iterator(out)) n += e.path().filename() == "batch.json";
  return n;
}

// `batch ARCHIVE -o OUT -j 1` started and sent `signal` once its first session is whole; its
// wait status, or -1 where it could not be started.
inline int BatchSignalledAfterFirstSession(const fs::path& archive, const fs::path& out, int signal) {
  const std::string cli = MOCAPTOPO_CLI, root = archive.string(), output = out.string();
  std::vector<const char*> argv = {cli.c_str(), "-q", "batch", root.c_str(), "-o", output.c_str(), "-j", "1", nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, cli.c_str(), nullptr, nullptr, const_cast<char* const*>(argv.data()), environ) != 0) return -1;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (FinishedSessions(out) < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, signal);
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

// The summary's rows without their timings.
inline nlohmann::json Untimed(nlohmann::json summary) {
  for (auto& s : summary["sessions"]) s.erase("seconds");
  for (auto& t : summary["trials"]) t.erase("seconds");
  return summary;
}

}  // namespace testing_batch
