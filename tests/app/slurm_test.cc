// `batch` over a real Slurm job array: scripts/slurm/local-cluster.sh brings up a one-node cluster
// from Debian's slurm-wlm and munge, scripts/slurm/submit.sh submits the shards and the merge.
// Skips, saying why, where Slurm is not installed (scripts/install-deps.sh installs it; CI has it).
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "batch_archive.h"
#include "cli_run.h"

namespace {

namespace fs = std::filesystem;
using testing_batch::Files;
using testing_batch::MakeArchive;
using testing_batch::ReadJson;
using testing_batch::Untimed;
using testing_cli::CliRun;
using testing_cli::Shell;

const std::string kScripts = std::string(MOCAPTOPO_SOURCE_DIR) + "/scripts/slurm";

// The value after "KEY=" in text, up to a blank or the end of the line; empty where absent.
std::string Field(const std::string& text, const std::string& key) {
  const size_t at = text.find(key + "=");
  if (at == std::string::npos) return "";
  const size_t begin = at + key.size() + 1;
  return text.substr(begin, text.find_first_of(" \n", begin) - begin);
}

bool Installed(const std::string& program) { return Shell("command -v " + program + " >/dev/null").exit_code == 0; }

// The cluster for one test, in its own folder and on its own ports; stopped however the test ends.
class LocalCluster {
 public:
  explicit LocalCluster(const fs::path& folder)
      : env_("MOCAPTOPO_SLURM_DIR=" + folder.string() + " MOCAPTOPO_SLURM_PORT=7217 SLURM_CONF=" +
             (folder / "slurm.conf").string() + " ") {
    started_ = Shell(env_ + kScripts + "/local-cluster.sh start");
  }
  ~LocalCluster() { Shell(env_ + kScripts + "/local-cluster.sh stop"); }
  const CliRun& started() const { return started_; }
  CliRun Run(const std::string& command) const { return Shell(env_ + command); }

  // Submits the array and the merge; returns their ids.
  std::pair<std::string, std::string> Submit(const fs::path& root, const fs::path& out, int tasks) const {
    const CliRun run = Run("MOCAPTOPO=" + std::string(MOCAPTOPO_CLI) + " " + kScripts + "/submit.sh " +
                           root.string() + " " + out.string() + " " + std::to_string(tasks));
    EXPECT_EQ(run.exit_code, 0) << run.out;
    const std::string array = Field(run.out, "array_job"), merge = Field(run.out, "merge_job");
    EXPECT_TRUE(!array.empty() && !merge.empty()) << run.out;
    return {array, merge};
  }

  // The job's state (RUNNING, COMPLETED, FAILED, CANCELLED...), as scontrol says.
  std::string State(const std::string& job) const {
    return Field(Run("scontrol show job " + job).out, "JobState");
  }

  // Waits until the job has ended; its final state.
  std::string AwaitEnd(const std::string& job, int seconds = 240) const {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(seconds);
    std::string state;
    while (std::chrono::steady_clock::now() < deadline) {
      state = State(job);
      if (state != "PENDING" && state != "RUNNING" && state != "CONFIGURING" && state != "COMPLETING" &&
          state != "REQUEUED" && !state.empty()) {
        return state;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    return "still " + state;
  }

 private:
  std::string env_;
  CliRun started_;
};

void ExpectNoTemporaries(const fs::path& out) {
  for (const auto& e : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

// A 3-task array, then the merge: the same summary and files as one `batch`. Then a run whose
// task 1 is cancelled while it runs: the merge names its shard, and submitting again completes
// the run through the batch's reuse.
TEST(SlurmBatch, ArrayThenMergeEqualsOneBatchAndACancelledTaskResumes) {
  for (const char* program : {"slurmctld", "slurmd", "munged", "mungekey", "sbatch"}) {
    if (!Installed(program)) GTEST_SKIP() << program << " not found: install slurm-wlm and munge (scripts/install-deps.sh)";
  }
  testing_files::ScratchDir dir;
  const fs::path archive = dir.path() / "archive", reference = dir.path() / "reference";
  MakeArchive(archive, 5, 300);
  ASSERT_EQ(testing_cli::Cli("-q batch " + archive.string() + " -o " + reference.string() + " -j 2").exit_code, 0);
  const nlohmann::json one_run = Untimed(ReadJson(reference / "summary.json"));

  const LocalCluster cluster(dir.path() / "slurm");
  ASSERT_EQ(cluster.started().exit_code, 0) << cluster.started().out;

  const fs::path out = dir.path() / "out";
  const auto [array, merge] = cluster.Submit(archive, out, 3);
  ASSERT_EQ(cluster.AwaitEnd(merge), "COMPLETED") << cluster.Run("cat " + out.string() + "/slurm/*.log").out;
  EXPECT_EQ(Untimed(ReadJson(out / "summary.json")), one_run);
  EXPECT_EQ(Files(out, {"shards", "slurm"}), Files(reference));
  for (int task = 0; task < 3; ++task) EXPECT_TRUE(fs::is_regular_file(out / "shards" / (std::to_string(task) + "-of-3.json")));

  // Task 1 cancelled mid-run: once its first session is done (its log says so), while it solves
  // its second. Its shard has no results; the others do.
  const fs::path cancelled = dir.path() / "cancelled";
  const auto [array2, merge2] = cluster.Submit(archive, cancelled, 3);
  const std::string task1 = array2 + "_1";
  const fs::path log = cancelled / "slurm" / ("batch-" + task1 + ".log");
  const auto first_done = [&] {
    return fs::exists(log) && testing_files::ReadAll(log.string()).find("[1/2] session") != std::string::npos;
  };
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(180);
  while (!first_done() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_TRUE(first_done()) << cluster.Run("cat " + cancelled.string() + "/slurm/*.log").out;
  ASSERT_EQ(cluster.State(task1), "RUNNING") << "task 1 ended before it could be cancelled";
  ASSERT_EQ(cluster.Run("scancel " + task1).exit_code, 0);
  EXPECT_EQ(cluster.AwaitEnd(task1), "CANCELLED");
  EXPECT_EQ(cluster.AwaitEnd(merge2), "FAILED") << "the merge should exit 4 with a shard missing";
  EXPECT_FALSE(fs::exists(cancelled / "shards" / "1-of-3.json"));
  const nlohmann::json partial = ReadJson(cancelled / "summary.json");
  int missing = 0;
  for (const auto& s : partial["sessions"]) {
    missing += s["status"] == "failed" && s["error"].get<std::string>().find("shard 1/3") != std::string::npos;
  }
  EXPECT_GE(missing, 1);
  ExpectNoTemporaries(cancelled);

  // Submitted again: shards 0 and 2 reuse everything, shard 1 its finished session, and only the
  // session it was solving is solved; the whole equals one batch.
  const auto [array3, merge3] = cluster.Submit(archive, cancelled, 3);
  ASSERT_EQ(cluster.AwaitEnd(merge3), "COMPLETED") << cluster.Run("cat " + cancelled.string() + "/slurm/*.log").out;
  const nlohmann::json resumed = ReadJson(cancelled / "summary.json");
  nlohmann::json untimed = Untimed(resumed);
  int reused = 0;
  for (auto& t : untimed["trials"]) {
    reused += t["status"] == "reused";
    if (t["status"] == "reused") t["status"] = "ok";
  }
  for (auto& s : untimed["sessions"]) {
    if (s["status"] == "reused") s["status"] = "ok";
  }
  EXPECT_EQ(untimed, one_run);
  EXPECT_EQ(reused, 4 * 4) << "of 5 sessions of 4 trials, all but the one cancelled mid-solve are reused";
  EXPECT_EQ(Files(cancelled, {"shards", "slurm"}), Files(reference));
  ExpectNoTemporaries(cancelled);
}

}  // namespace
