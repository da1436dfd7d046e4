// How `batch --shard I/N` deals an archive's sessions among N shards.
#include <algorithm>
#include <numeric>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "batch.h"

namespace app {
namespace {

std::vector<SessionPlan> Sessions(const std::vector<size_t>& frames) {
  std::vector<SessionPlan> sessions;
  for (size_t i = 0; i < frames.size(); ++i) {
    SessionPlan plan;
    plan.folder = "subject" + std::to_string(1000 + i);
    plan.frames = frames[i];
    sessions.push_back(plan);
  }
  return sessions;
}

// Every session in exactly one shard, each shard in path order.
void ExpectAPartition(const std::vector<std::vector<size_t>>& shards, size_t sessions) {
  std::multiset<size_t> dealt;
  for (const auto& shard : shards) {
    EXPECT_TRUE(std::is_sorted(shard.begin(), shard.end()));
    dealt.insert(shard.begin(), shard.end());
  }
  std::multiset<size_t> all;
  for (size_t i = 0; i < sessions; ++i) all.insert(i);
  EXPECT_EQ(dealt, all);
}

TEST(BatchShards, DealtLongestFirstToTheLightestShard) {
  // Longest first, each to the lightest shard: 1000->0, 900->1, 800->2, then 300->2 (800 so far),
  // 200->1 (900), 100->0 (1000): 1100 frames each.
  const auto shards = DealShards(Sessions({300, 1000, 200, 900, 100, 800}), 3);
  ASSERT_EQ(shards.size(), 3u);
  EXPECT_EQ(shards[0], (std::vector<size_t>{1, 4}));
  EXPECT_EQ(shards[1], (std::vector<size_t>{2, 3}));
  EXPECT_EQ(shards[2], (std::vector<size_t>{0, 5}));
}

// On random archives (fixed seeds) the shards carry similar frames: the heaviest exceeds the
// lightest by no more than the longest session (what dealing longest first guarantees), and the
// same archive deals the same way every time.
TEST(BatchShards, ShardsCarrySimilarFramesOnRandomArchives) {
  for (unsigned seed = 1; seed <= 50; ++seed) {
    std::mt19937 random(seed);
    std::uniform_int_distribution<size_t> count(1, 60), length(100, 20000);
    std::vector<size_t> frames(count(random));
    for (auto& f : frames) f = length(random);
    const size_t n = 1 + seed % 7;
    const auto sessions = Sessions(frames);
    const auto shards = DealShards(sessions, n);
    ASSERT_EQ(shards.size(), n);
    ExpectAPartition(shards, sessions.size());
    std::vector<size_t> load;
    for (const auto& shard : shards) {
      load.push_back(std::accumulate(shard.begin(), shard.end(), size_t{0},
                                     [&](size_t sum, size_t i) { return sum + frames[i]; }));
    }
    const size_t longest = *std::max_element(frames.begin(), frames.end());
    EXPECT_LE(*std::max_element(load.begin(), load.end()) - *std::min_element(load.begin(), load.end()), longest)
        << "seed " << seed;
    EXPECT_EQ(DealShards(sessions, n), shards) << "seed " << seed;
  }
}

TEST(BatchShards, MoreShardsThanSessionsLeavesSomeEmpty) {
  const auto shards = DealShards(Sessions({10, 20}), 4);
  ASSERT_EQ(shards.size(), 4u);
  ExpectAPartition(shards, 2);
  EXPECT_EQ(shards[0], (std::vector<size_t>{1}));
  EXPECT_EQ(shards[1], (std::vector<size_t>{0}));
  EXPECT_TRUE(shards[2].empty());
  EXPECT_TRUE(shards[3].empty());
}

TEST(BatchShards, ShardFileNamesIndexAndCount) {
  EXPECT_EQ(ShardFile("out", {2, 5}), "out/shards/2-of-5.json");
}

}  // namespace
}  // namespace app
