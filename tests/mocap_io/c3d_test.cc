#include "mocap_io/c3d.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "../shared_data.h"
#include "../test_names.h"
#include "c3d_builder.h"
#include "test_files.h"
#include "mocap_io/io_error.h"

namespace mocap {

// Test names and messages show a processor by its name (found by argument-dependent lookup).
void PrintTo(C3dProcessor processor, std::ostream* out) { *out << ToString(processor); }

namespace {

using testing_files::C3dBuilder;
using testing_files::C3dSpec;

C3dFile Parse(const C3dSpec& spec) {
  const std::vector<std::uint8_t> bytes = C3dBuilder(spec).Build();
  return ParseC3d(bytes, "built.c3d");
}

class C3dEveryFormat
    : public ::testing::TestWithParam<std::tuple<C3dProcessor, bool>> {};

TEST_P(C3dEveryFormat, DecodesPointsLabelsAndMissingSamples) {
  C3dSpec spec;
  spec.processor = std::get<0>(GetParam());
  spec.float_data = std::get<1>(GetParam());
  spec.position = [](int t, int k) -> std::optional<std::array<double, 3>> {
    if (t == 3 && k == 1) return std::nullopt;
    return std::array<double, 3>{100.5 * k - 3.2 * t, -250.0 + t, 0.1 * k * t};
  };
  const C3dFile c3d = Parse(spec);
  EXPECT_EQ(c3d.processor, spec.processor);
  EXPECT_EQ(c3d.float_data, spec.float_data);
  const MarkerRecording& rec = c3d.recording;
  ASSERT_EQ(rec.NumFrames(), 10u);
  ASSERT_EQ(rec.NumPoints(), 3u);
  EXPECT_EQ(rec.labels, (std::vector<std::string>{"M1", "M2", "M3"}));
  EXPECT_EQ(rec.rate, 100.0);
  const double tolerance = spec.float_data ? 1e-4 : spec.scale / 2;
  // A float file's points in single precision, its own values bit for bit; an integer file's
  // exactly, in double.
  EXPECT_EQ(rec.precision(), spec.float_data ? MarkerRecording::Precision::kSingle : MarkerRecording::Precision::kDouble);
  for (int t = 0; t < 10; ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto p = spec.position(t, k);
      ASSERT_EQ(rec.Present(t, k), p.has_value());
      if (!p) continue;
      for (int axis = 0; axis < 3; ++axis) {
        EXPECT_NEAR(rec.At(t, k, axis), (*p)[axis], tolerance);
        if (spec.float_data) {
          EXPECT_EQ(rec.At(t, k, axis), static_cast<double>(static_cast<float>((*p)[axis])));
        } else {
          // The file's integer times its scale, which the file holds as a float.
          const double scale = static_cast<float>(spec.scale);
          EXPECT_EQ(rec.At(t, k, axis), std::round((*p)[axis] / spec.scale) * scale);
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, C3dEveryFormat,
    ::testing::Combine(::testing::Values(C3dProcessor::kIntel, C3dProcessor::kDec,
                                         C3dProcessor::kMips),
                       ::testing::Bool()),
    [](const auto& info) {
      return std::string(ToString(std::get<0>(info.param))) + (std::get<1>(info.param) ? "Float" : "Integer");
    });

TEST(C3d, ParametersKeepTypesDimensionsAndLocks) {
  const C3dFile c3d = Parse(C3dSpec{});
  const C3dParameter* used = c3d.Find("point", "used");
  ASSERT_NE(used, nullptr);
  EXPECT_TRUE(used->locked);
  EXPECT_EQ(used->type, 2);
  EXPECT_TRUE(used->dimensions.empty());
  EXPECT_EQ(used->numbers, std::vector<double>{3});
  const C3dParameter* labels = c3d.Find("POINT", "LABELS");
  ASSERT_NE(labels, nullptr);
  EXPECT_FALSE(labels->locked);
  EXPECT_EQ(labels->dimensions, (std::vector<int>{8, 3}));
  EXPECT_EQ(labels->strings, (std::vector<std::string>{"M1", "M2", "M3"}));  // blanks trimmed
}

TEST(C3d, MoreThan255PointsReadLabels2) {
  C3dSpec spec;
  spec.points = 300;
  spec.frames = 2;
  const C3dFile c3d = Parse(spec);
  ASSERT_EQ(c3d.recording.labels.size(), 300u);
  EXPECT_EQ(c3d.recording.labels[254], "M255");
  EXPECT_EQ(c3d.recording.labels[299], "M300");
}

TEST(C3d, FrameCountsBeyond65535ComeFromTheTrialFields) {
  C3dSpec spec;
  spec.points = 1;
  spec.frames = 70000;
  spec.first_frame = 5;
  spec.frames_in_trial_fields = true;
  spec.float_data = true;
  const C3dFile c3d = Parse(spec);
  EXPECT_EQ(c3d.recording.NumFrames(), 70000u);
  EXPECT_EQ(c3d.recording.first_frame, 5);
  EXPECT_NEAR(c3d.recording.At(69999, 0, 2), 0.5 * 69999, 0.05);
}

TEST(C3d, FrameCountsBeyond65535FromAFloatPointFrames) {
  C3dSpec spec;
  spec.points = 1;
  spec.frames = 66000;
  spec.point_frames_as_float = true;
  C3dBuilder builder(spec);
  std::vector<std::uint8_t> bytes = builder.Build();
  bytes[8] = bytes[9] = 0xFF;  // the header's last frame saturated at 65535
  const C3dFile c3d = ParseC3d(bytes, "float-frames.c3d");
  EXPECT_EQ(c3d.recording.NumFrames(), 66000u);
}

// Force plates or EMG alone: no points, and the frames the header declares; the channels' count,
// rate and labels are described.
TEST(C3d, AnalogOnlyFileKeepsItsFramesAndDescribesItsChannels) {
  C3dSpec spec;
  spec.points = 0;
  spec.frames = 4564;
  spec.analog_channels = 3;
  spec.analog_samples_per_frame = 10;
  spec.analog_labels = {"FX", "FY", "EMG1"};
  const C3dFile c3d = Parse(spec);
  EXPECT_EQ(c3d.recording.NumPoints(), 0u);
  EXPECT_EQ(c3d.frames, 4564u);
  EXPECT_EQ(c3d.analog.channels, 3u);
  EXPECT_DOUBLE_EQ(c3d.analog.rate, 1000.0);
  EXPECT_EQ(c3d.analog.labels, (std::vector<std::string>{"FX", "FY", "EMG1"}));
  testing_files::ScratchDir dir;
  const std::vector<std::uint8_t> bytes = C3dBuilder(spec).Build();
  std::ofstream(dir.File("analog.c3d"), std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  EXPECT_EQ(C3dDeclaredFrames(dir.File("analog.c3d")), 4564u);
}

TEST(C3d, AnalogSamplesBetweenFramesAreSkipped) {
  C3dSpec spec;
  spec.analog_channels = 4;
  spec.analog_samples_per_frame = 5;
  const C3dFile c3d = Parse(spec);
  EXPECT_NEAR(c3d.recording.At(9, 2, 0), 20.0 + 9, 0.05);
}

TEST(C3d, UnitsAreNormalisedToMillimetres) {
  C3dSpec spec;
  spec.units = "m";
  spec.float_data = true;
  const C3dFile c3d = Parse(spec);
  EXPECT_EQ(c3d.recording.units, "mm");
  EXPECT_EQ(c3d.recording.file_units, "m");
  EXPECT_EQ(c3d.recording.file_unit_scale, 1000.0);
  EXPECT_NEAR(c3d.recording.At(2, 1, 0), 1000.0 * (10.0 + 2), 1e-3);
  // Metres to millimetres rounds again, and a float would round once more: held as double.
  EXPECT_EQ(c3d.recording.precision(), MarkerRecording::Precision::kDouble);
}

// ReadC3d maps the file's data a 4 MiB window at a time and lets each go once read: the
// recording must be the one parsed from the whole file in memory.
TEST(C3d, AFileReadInWindowsIsTheFileParsedWhole) {
  for (const bool float_data : {true, false}) {
    C3dSpec spec;
    spec.float_data = float_data;
    spec.points = 135;
    spec.frames = 5000;  // 10.8 MB of float points, 5.4 MB of integers: more than one window
    spec.position = [](int t, int k) -> std::optional<std::array<double, 3>> {
      if ((t + k) % 97 == 0) return std::nullopt;
      return std::array<double, 3>{0.37 * t + k, 1000.0 - 0.11 * t * k / 50.0, 3.0 * k - 0.5 * t};
    };
    const std::vector<std::uint8_t> bytes = C3dBuilder(spec).Build();
    testing_files::ScratchDir dir;
    const std::string path = dir.Write("big.c3d", std::string(bytes.begin(), bytes.end()));
    const MarkerRecording windowed = ReadC3d(path).recording;
    const MarkerRecording whole = ParseC3d(bytes, path).recording;
    ASSERT_EQ(windowed.NumFrames(), 5000u);
    ASSERT_EQ(windowed.NumSamples(), whole.NumSamples());
    size_t differ = 0, present = 0;
    for (size_t t = 0; t < 5000; ++t) {
      for (size_t k = 0; k < 135; ++k) {
        present += whole.Present(t, k);
        for (int axis = 0; axis < 3; ++axis) {
          const double a = windowed.At(t, k, axis), b = whole.At(t, k, axis);
          differ += !(a == b || (std::isnan(a) && std::isnan(b)));
        }
      }
    }
    EXPECT_EQ(differ, 0u) << (float_data ? "float" : "integer");
    EXPECT_GT(present, 5000u * 130);
  }
}

TEST(C3d, DuplicateAndBlankLabelsAreMadeUniqueDeterministically) {
  C3dSpec spec;
  spec.points = 5;
  spec.labels = {"KNEE", "KNEE", "", "KNEE_2", "KNEE"};
  const C3dFile c3d = Parse(spec);
  EXPECT_EQ(c3d.stated_labels, (std::vector<std::string>{"KNEE", "KNEE", "", "KNEE_2", "KNEE"}));
  EXPECT_EQ(c3d.recording.labels,
            (std::vector<std::string>{"KNEE", "KNEE_3", "POINT3", "KNEE_2", "KNEE_4"}));
  EXPECT_FALSE(c3d.warnings.empty());
}

// Points that a model computed (Plug-in Gait's angles, forces, moments and powers) are named by
// the POINT type parameters, and by TYPE_GROUPS for a type of the vendor's own; markers are not.
TEST(C3d, PointTypeParametersNameTheComputedPoints) {
  C3dSpec spec;
  spec.points = 6;
  spec.labels = {"LASI", "LKneeA", "LKNE", "LHipP", "LKneeA", "CoM"};  // LABELS holds 8 characters
  spec.point_strings = {{"ANGLES", {"LKneeA", "NotInTheFile"}},
                        {"POWERS", {"LHipP"}},
                        {"TYPE_GROUPS", {"ANGLES", "ANGLE", "POWERS", "POWER", "CENTRES", "CENTRE", "MARKERS", "MARKER"}},
                        {"CENTRES", {"CoM"}},
                        {"MARKERS", {"LASI", "LKNE"}}};
  const C3dFile c3d = Parse(spec);
  // The repeated label is named as the recording names it.
  EXPECT_EQ(c3d.computed_labels, (std::vector<std::string>{"LKneeA", "LHipP", "LKneeA_2", "CoM"}));
  C3dSpec markers_only;
  markers_only.point_strings = {{"TYPE_GROUPS", {"LABELS", "MARKER"}}};
  EXPECT_TRUE(Parse(markers_only).computed_labels.empty());
}

TEST(C3d, ZeroLengthStringsWithAnAbsurdCountAreReadAsNone) {
  C3dSpec spec;
  spec.huge_empty_strings = true;
  const C3dFile c3d = Parse(spec);
  const C3dParameter* descriptions = c3d.Find("POINT", "DESCRIPTIONS");
  ASSERT_NE(descriptions, nullptr);
  EXPECT_TRUE(descriptions->strings.empty());
  EXPECT_EQ(c3d.recording.NumPoints(), 3u);  // the rest of the file reads as usual
}

TEST(C3d, DimensionsWhoseProductOverflowsAreADamagedRecord) {
  C3dSpec spec;
  spec.overflowing_dimensions = true;
  const std::vector<std::uint8_t> bytes = C3dBuilder(spec).Build();
  try {
    ParseC3d(bytes, "overflow.c3d");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(e.reason().find("HUGE"), std::string::npos) << e.what();
  }
}

// Malformed files: each ends in an IoError naming the byte and the reason, never a crash.
struct Damage {
  const char* what;
  std::function<void(std::vector<std::uint8_t>&)> apply;
  const char* reason;
};

void PrintTo(const Damage& damage, std::ostream* out) { *out << damage.what << ": " << damage.reason; }
class C3dMalformed : public ::testing::TestWithParam<Damage> {};

TEST_P(C3dMalformed, FailsWithTheByteAndTheReason) {
  std::vector<std::uint8_t> bytes = C3dBuilder(C3dSpec{}).Build();
  GetParam().apply(bytes);
  try {
    ParseC3d(bytes, "damaged.c3d");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), "damaged.c3d");
    EXPECT_NE(e.reason().find(GetParam().reason), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, C3dMalformed,
    ::testing::Values(
        Damage{"empty", [](auto& b) { b.clear(); }, "empty"},
        Damage{"header only", [](auto& b) { b.erase(b.begin() + 300, b.end()); }, "shorter than"},
        Damage{"no magic", [](auto& b) { b[1] = 0; }, "not a C3D file"},
        Damage{"parameters past the end", [](auto& b) { b[0] = 200; }, "outside the file"},
        Damage{"unknown processor", [](auto& b) { b[512 + 3] = 99; }, "processor"},
        Damage{"truncated data", [](auto& b) { b.erase(b.end() - 412, b.end()); }, "truncated"},
        Damage{"absurd frame count", [](auto& b) { b[8] = b[9] = 0x7F; }, "truncated"},
        Damage{"data past the end", [](auto& b) { b[16] = 0xFF; b[17] = 0x7F; }, "outside the file"},
        Damage{"record overruns", [](auto& b) { b[512 + 4 + 2 + 5 + 2 + 1] = 200; }, "past the record"}),
    [](const auto& info) { return testing_names::Sanitized(info.param.what); });

// Shared samples: the same recording in every processor format decodes to the same values.
void ExpectSameRecording(const C3dFile& a, const C3dFile& b, double tolerance) {
  ASSERT_EQ(a.recording.NumFrames(), b.recording.NumFrames());
  ASSERT_EQ(a.recording.NumPoints(), b.recording.NumPoints());
  EXPECT_EQ(a.recording.labels, b.recording.labels);
  size_t compared = 0;
  for (size_t t = 0; t < a.recording.NumFrames(); ++t) {
    for (size_t k = 0; k < a.recording.NumPoints(); ++k) {
      ASSERT_EQ(a.recording.Present(t, k), b.recording.Present(t, k)) << t << " " << k;
      if (!a.recording.Present(t, k)) continue;
      for (int axis = 0; axis < 3; ++axis) {
        ASSERT_NEAR(a.recording.At(t, k, axis), b.recording.At(t, k, axis), tolerance)
            << "frame " << t << " point " << k;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, a.recording.NumFrames());
}

TEST(C3dSamples, Sample01InEveryProcessorFormatIsOneRecording) {
  REQUIRE_SHARED_DATA(shared);
  const auto dir = shared / "samples/c3d/c3d.org/sample01";
  const C3dFile pi = ReadC3d((dir / "Eb015pi.c3d").string());
  const C3dFile pr = ReadC3d((dir / "Eb015pr.c3d").string());
  const C3dFile vi = ReadC3d((dir / "Eb015vi.c3d").string());
  const C3dFile vr = ReadC3d((dir / "Eb015vr.c3d").string());
  EXPECT_EQ(vi.processor, C3dProcessor::kDec);
  EXPECT_TRUE(vr.float_data);
  const double int_step = std::abs(pi.point_scale);
  ExpectSameRecording(pi, vi, 1e-9);
  ExpectSameRecording(pr, vr, 1e-3);
  ExpectSameRecording(pi, pr, int_step);
}

// Plug-in Gait's output stored as points: 12 angles, 10 forces, 8 moments and 6 powers.
TEST(C3dSamples, PlugInGaitsComputedPointsAreNamed) {
  REQUIRE_SHARED_DATA(shared);
  const C3dFile c3d = ReadC3d((shared / "samples/c3d/PiG/PiG_Motion3_FF.c3d").string());
  EXPECT_EQ(c3d.computed_labels.size(), 36u);
  const auto named = [&](const std::string& label) {
    return std::find(c3d.computed_labels.begin(), c3d.computed_labels.end(), label) != c3d.computed_labels.end();
  };
  EXPECT_TRUE(named("LHipAnglesV"));
  EXPECT_TRUE(named("RGroundReactionForce"));
  EXPECT_TRUE(named("LHipPower"));
  EXPECT_FALSE(named("LASI"));
  EXPECT_FALSE(named("LKNE"));
}

TEST(C3dSamples, Sample02PcDecAndSgiAreOneRecording) {
  REQUIRE_SHARED_DATA(shared);
  const auto dir = shared / "samples/c3d/c3d.org/sample02";
  const C3dFile pc_int = ReadC3d((dir / "pc_int.c3d").string());
  const C3dFile pc_real = ReadC3d((dir / "pc_real.c3d").string());
  const C3dFile sgi_int = ReadC3d((dir / "sgi_int.c3d").string());
  const C3dFile sgi_real = ReadC3d((dir / "sgi_real.c3d").string());
  EXPECT_EQ(sgi_int.processor, C3dProcessor::kMips);
  {
    SCOPED_TRACE("pc_int / sgi_int");
    ExpectSameRecording(pc_int, sgi_int, 1e-9);
  }
  {
    SCOPED_TRACE("pc_real / sgi_real");
    ExpectSameRecording(pc_real, sgi_real, 1e-9);
  }
  {
    // The DEC file was converted with other rounding: its integers differ by one step in places.
    SCOPED_TRACE("pc_int / DEC_INT");
    ExpectSameRecording(pc_int, ReadC3d((dir / "DEC_INT.C3D").string()),
                        1.001 * std::abs(pc_int.point_scale));
  }
  {
    SCOPED_TRACE("pc_real / Dec_real");
    ExpectSameRecording(pc_real, ReadC3d((dir / "Dec_real.c3d").string()), 1e-3);
  }
  ExpectSameRecording(pc_int, pc_real, std::abs(pc_int.point_scale));
}

TEST(C3dSamples, DanceReadsDespiteItsVendorFaults) {
  REQUIRE_SHARED_DATA(shared);
  const C3dFile dance = ReadC3d((shared / "samples/c3d/c3d.org/sample13/Dance.c3d").string());
  EXPECT_EQ(dance.recording.NumPoints(), 40u);
  EXPECT_EQ(dance.recording.NumFrames(), 499u);
  EXPECT_TRUE(dance.float_data);
  const C3dParameter* data_start = dance.Find("POINT", "DATA_START");
  ASSERT_NE(data_start, nullptr);
  EXPECT_EQ(data_start->numbers.at(0), 0.0);  // the fault: the header's pointer is used
  const C3dParameter* offset = dance.Find("ANALOG", "OFFSET");
  ASSERT_NE(offset, nullptr);
  EXPECT_EQ(offset->type, 4);  // stored as float
  size_t present = 0;
  for (size_t t = 0; t < 499; ++t) present += dance.recording.Present(t, 0);
  EXPECT_GT(present, 100u);
}

TEST(C3dSamples, MacSampleIsReadAsMips) {
  REQUIRE_SHARED_DATA(shared);
  const C3dFile mac = ReadC3d((shared / "samples/c3d/c3d.org/sample06/MACsample.c3d").string());
  EXPECT_EQ(mac.processor, C3dProcessor::kMips);
  EXPECT_GT(mac.recording.NumFrames(), 0u);
  EXPECT_GT(mac.recording.NumPoints(), 0u);
  // Physical coordinates: a few metres at most.
  for (size_t k = 0; k < mac.recording.NumPoints(); ++k) {
    if (mac.recording.Present(0, k)) {
      EXPECT_LT(std::abs(mac.recording.At(0, k, 0)), 10000.0);
    }
  }
}

TEST(C3dSamples, DamagedParameterSectionReadsWhatIsSound) {
  REQUIRE_SHARED_DATA(shared);
  const std::string path = (shared / "samples/c3d/c3d.org/sample18/bad_parameter_section.c3d").string();
  // As another open reader reads it: 45 points, 332 frames; the damaged LABELS record skipped.
  const C3dFile c3d = ReadC3d(path);
  EXPECT_EQ(c3d.recording.NumPoints(), 45u);
  EXPECT_EQ(c3d.recording.NumFrames(), 332u);
  ASSERT_FALSE(c3d.warnings.empty());
  EXPECT_NE(c3d.warnings.back().find("damaged"), std::string::npos) << c3d.warnings.back();
}

// type1.C3D: the reference library read it as if it had no analog samples; the file's layout
// says otherwise. With the 6 analog words a frame the data fill the file to its last block and
// every trajectory is smooth; without them they are not.
TEST(C3dSamples, Type1AnalogLayoutGivesSmoothTrajectories) {
  REQUIRE_SHARED_DATA(shared);
  const C3dFile c3d = ReadC3d((shared / "samples/c3d/c3d.org/sample28/type1.C3D").string());
  const MarkerRecording& rec = c3d.recording;
  double step_sum = 0.0;
  int steps = 0;
  for (size_t t = 1; t < rec.NumFrames(); ++t) {
    for (size_t k = 0; k < rec.NumPoints(); ++k) {
      if (!rec.Present(t, k) || !rec.Present(t - 1, k)) continue;
      for (int axis = 0; axis < 3; ++axis) step_sum += std::abs(rec.At(t, k, axis) - rec.At(t - 1, k, axis));
      ++steps;
    }
  }
  ASSERT_GT(steps, 1000);
  EXPECT_LT(step_sum / steps, 50.0);  // mm a frame at 100 Hz: walking, not noise
}

}  // namespace
}  // namespace mocap
