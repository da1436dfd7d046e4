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

// Keeping some points keeps their labels and every frame's samples, in either precision.
TEST(MarkerRecording, KeepPointsKeepsTheirLabelsAndSamples) {
  for (const auto precision : {MarkerRecording::Precision::kDouble, MarkerRecording::Precision::kSingle}) {
    MarkerRecording rec;
    rec.labels = {"A", "B", "C", "D"};
    rec.ResizeMissing(5, precision);
    for (size_t t = 0; t < 5; ++t) {
      for (size_t p = 0; p < 4; ++p) {
        if (t == 2 && p == 3) continue;  // missing
        for (int a = 0; a < 3; ++a) rec.Set(t, p, a, 100.0 * static_cast<double>(t) + 10.0 * static_cast<double>(p) + a);
      }
    }
    rec.KeepPoints({1, 3});
    EXPECT_EQ(rec.labels, (std::vector<std::string>{"B", "D"}));
    ASSERT_EQ(rec.NumFrames(), 5u);
    for (size_t t = 0; t < 5; ++t) {
      EXPECT_EQ(rec.At(t, 0, 2), 100.0 * static_cast<double>(t) + 12.0);
      if (t == 2) {
        EXPECT_FALSE(rec.Present(t, 1));
      } else {
        EXPECT_EQ(rec.At(t, 1, 0), 100.0 * static_cast<double>(t) + 30.0);
      }
    }
  }
}

// MissingSamples counts what Present() says is missing, in either precision and for 2-D tracks,
// a sample missing where its first coordinate is (a present sample's other coordinates may be
// anything).
TEST(MarkerRecording, MissingSamplesCountsWhatPresentCallsMissing) {
  for (const auto precision : {MarkerRecording::Precision::kDouble, MarkerRecording::Precision::kSingle}) {
    for (const int dims : {2, 3, 4}) {
      MarkerRecording rec;
      rec.dims = dims;
      rec.labels = {"A", "B", "C"};
      rec.ResizeMissing(7, precision);
      EXPECT_EQ(rec.MissingSamples(), 21u);
      for (size_t t = 0; t < 7; ++t) {
        for (size_t p = 0; p < 3; ++p) {
          if ((t + p) % 3 == 0) continue;  // left missing
          rec.Set(t, p, 0, 1.0);
          if (p == 1) rec.Set(t, p, 1, std::nan(""));  // a later coordinate does not decide
        }
      }
      size_t missing = 0;
      for (size_t t = 0; t < 7; ++t) {
        for (size_t p = 0; p < 3; ++p) missing += rec.Present(t, p) ? 0 : 1;
      }
      EXPECT_EQ(missing, 7u);
      EXPECT_EQ(rec.MissingSamples(), missing) << dims << " dims";
    }
  }
  EXPECT_EQ(MarkerRecording().MissingSamples(), 0u);
}

}  // namespace
}  // namespace mocap
