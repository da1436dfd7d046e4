#include "mocap_io/marker_recording.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace mocap {
namespace {

TEST(MarkerRecording, ResizeMissingLeavesEverySampleMissingAtAnySize) {
  MarkerRecording rec;
  for (int p = 0; p < 135; ++p) rec.labels.push_back("M" + std::to_string(p));
  for (const size_t frames : {size_t{20000}, size_t{3}, size_t{25000}, size_t{0}, size_t{7}}) {
    rec.ResizeMissing(frames);  // 20 000 frames: 65 MB, on huge pages where the system has them
    ASSERT_EQ(rec.NumFrames(), frames);
    EXPECT_TRUE(std::all_of(rec.doubles().begin(), rec.doubles().end(), [](double v) { return std::isnan(v); }))
        << frames << " frames";
    if (frames > 0) {
      rec.Set(frames - 1, 134, 0, 1.5);
      EXPECT_TRUE(rec.Present(frames - 1, 134));
      EXPECT_FALSE(rec.Present(frames - 1, 133));
    }
  }
}

}  // namespace
}  // namespace mocap
