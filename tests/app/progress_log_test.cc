#include "progress_log.h"

#include <vector>

#include <gtest/gtest.h>

namespace app {
namespace {

using namespace std::chrono_literals;

// The items of a 20-item step that get an info line, the items done `step` apart.
std::vector<int> DueItems(ProgressThrottle::Clock::duration step) {
  ProgressThrottle throttle(2s);
  std::vector<int> due;
  const ProgressThrottle::Clock::time_point start{};
  for (int done = 1; done <= 20; ++done) {
    if (throttle.Due(done, 20, start + done * step)) due.push_back(done);
  }
  return due;
}

TEST(ProgressThrottle, AQuickStepHasNoLineAndALongOneALineEveryFewSeconds) {
  EXPECT_TRUE(DueItems(10ms).empty());
  EXPECT_TRUE(DueItems(100ms).empty());  // 1.9 s from the first item to the last
  // One item a second: every second item from the third, and the last.
  EXPECT_EQ(DueItems(1s), (std::vector<int>{3, 5, 7, 9, 11, 13, 15, 17, 19, 20}));
  // Slower than the throttle: every item but the first.
  const std::vector<int> slow = DueItems(5s);
  ASSERT_EQ(slow.size(), 19u);
  EXPECT_EQ(slow.front(), 2);
  EXPECT_EQ(slow.back(), 20);
}

TEST(ProgressThrottle, TheLastItemHasALineOnlyAfterAnEarlierOne) {
  ProgressThrottle throttle(2s);
  const ProgressThrottle::Clock::time_point start{};
  EXPECT_FALSE(throttle.Due(1, 3, start));
  EXPECT_FALSE(throttle.Due(2, 3, start + 1s));
  EXPECT_FALSE(throttle.Due(3, 3, start + 1500ms));
}

}  // namespace
}  // namespace app
