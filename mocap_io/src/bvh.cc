#include "mocap_io/bvh.h"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "decimal.h"
#include "file_bytes.h"
#include "mocap_io/io_error.h"

namespace mocap {
namespace {

// Whitespace-separated tokens with the line each starts on.
class Tokens {
 public:
  Tokens(std::string_view text, const std::string& name) : text_(text), name_(name) {}

  bool Done() {
    Skip();
    return pos_ >= text_.size();
  }
  size_t line() const { return line_; }

  std::string_view Next(const char* expected) {
    Skip();
    if (pos_ >= text_.size()) {
      line_ = last_token_line_;  // name the last line that held anything
      Fail(std::string("the file ends where ") + expected + " was expected");
    }
    last_token_line_ = line_;
    const size_t start = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    return text_.substr(start, pos_ - start);
  }
  void Expect(std::string_view word) {
    const std::string_view got = Next(std::string(word).c_str());
    if (got != word) Fail("expected '" + std::string(word) + "', found '" + std::string(got) + "'");
  }
  // The next token as a number, false at the end of the text. A plain decimal is read where it
  // stands; any other token takes Number's path, which reads it or names the fault.
  bool NextNumber(const char* what, double* v) {
    Skip();
    if (pos_ >= text_.size()) return false;
    const char* const end = text_.data() + text_.size();
    const char* const stop = ReadDecimal(text_.data() + pos_, end, v);
    if (stop != nullptr && (stop == end || IsSpace(*stop))) {
      last_token_line_ = line_;
      pos_ = static_cast<size_t>(stop - text_.data());
    } else {
      *v = Number(what);
    }
    return true;
  }
  double Number(const char* what) {
    const std::string_view token = Next(what);
    const std::optional<double> v = ReadNumber(token);
    if (!v || !std::isfinite(*v)) Fail(std::string(what) + ": '" + std::string(token) + "' is not a number");
    return *v;
  }
  // The rest of the current line (a joint name may hold spaces).
  std::string RestOfLine() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    std::string s(text_.substr(start, pos_ - start));
    while (!s.empty() && IsSpace(s.back())) s.pop_back();
    return s;
  }
  [[noreturn]] void FailAtLastToken(const std::string& reason) const {
    throw IoError(name_, "line " + std::to_string(last_token_line_), reason);
  }
  [[noreturn]] void Fail(const std::string& reason) const {
    throw IoError(name_, "line " + std::to_string(line_), reason);
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
  void Skip() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }

  std::string_view text_;
  const std::string& name_;
  size_t pos_ = 0;
  size_t line_ = 1;
  size_t last_token_line_ = 1;
};

Channel ParseChannel(Tokens& tokens) {
  static const std::map<std::string, Channel, std::less<>> kChannels{
      {"Xposition", Channel::kXposition}, {"Yposition", Channel::kYposition},
      {"Zposition", Channel::kZposition}, {"Xrotation", Channel::kXrotation},
      {"Yrotation", Channel::kYrotation}, {"Zrotation", Channel::kZrotation}};
  const std::string_view token = tokens.Next("a channel name");
  for (const auto& [name, channel] : kChannels) {
    if (token.size() == name.size() &&
        std::equal(token.begin(), token.end(), name.begin(),
                   [](char a, char b) { return std::tolower(a) == std::tolower(b); })) {
      return channel;
    }
  }
  tokens.Fail("unknown channel '" + std::string(token) + "'");
}

Eigen::Vector3d ParseOffset(Tokens& tokens) {
  tokens.Expect("OFFSET");
  Eigen::Vector3d v;
  for (int axis = 0; axis < 3; ++axis) v[axis] = tokens.Number("an OFFSET coordinate");
  return v;
}

// A joint's block after its name: { OFFSET, CHANNELS, children, End Site }. The joint is
// added before its children, so that parents come first.
void ParseJoint(Tokens& tokens, Skeleton& skeleton, int parent, std::string name, int depth) {
  if (depth > 1000) tokens.Fail("the hierarchy is nested more than 1000 deep");
  tokens.Expect("{");
  const auto index = static_cast<int>(skeleton.joints.size());
  skeleton.joints.push_back({std::move(name), parent, ParseOffset(tokens), {}, std::nullopt});
  while (true) {
    const std::string_view word = tokens.Next("CHANNELS, JOINT, End Site or }");
    if (word == "CHANNELS") {
      const double count = tokens.Number("the channel count");
      if (count < 0 || count > 64 || count != std::floor(count)) {
        tokens.Fail("a channel count must be a whole number from 0 to 64");
      }
      std::vector<Channel>& channels = skeleton.joints[index].channels;
      channels.clear();
      for (int c = 0; c < static_cast<int>(count); ++c) channels.push_back(ParseChannel(tokens));
    } else if (word == "JOINT") {
      ParseJoint(tokens, skeleton, index, tokens.RestOfLine(), depth + 1);
    } else if (word == "End") {
      tokens.Expect("Site");
      tokens.Expect("{");
      skeleton.joints[index].end_site = ParseOffset(tokens);
      tokens.Expect("}");
    } else if (word == "}") {
      return;
    } else {
      tokens.Fail("expected CHANNELS, JOINT, End Site or }, found '" + std::string(word) + "'");
    }
  }
}

void WriteNumber(std::ostream& out, double v) {
  char buffer[32];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);
  out.write(buffer, end - buffer);
}

void WriteJoint(std::ostream& out, const Skeleton& skeleton,
                const std::vector<std::vector<int>>& children, int j, int depth,
                std::vector<int>& written) {
  written.push_back(j);
  const std::string indent(static_cast<size_t>(depth), '\t');
  const SkeletonJoint& joint = skeleton.joints[j];
  out << indent << (joint.parent < 0 ? "ROOT " : "JOINT ") << joint.name << "\n" << indent << "{\n";
  out << indent << "\tOFFSET";
  for (int axis = 0; axis < 3; ++axis) {
    out << ' ';
    WriteNumber(out, joint.offset[axis]);
  }
  out << "\n" << indent << "\tCHANNELS " << joint.channels.size();
  for (const Channel c : joint.channels) out << ' ' << ToString(c);
  out << "\n";
  for (const int child : children[j]) WriteJoint(out, skeleton, children, child, depth + 1, written);
  if (children[j].empty() || joint.end_site) {
    const Eigen::Vector3d tip = joint.end_site.value_or(Eigen::Vector3d::Zero());
    out << indent << "\tEnd Site\n" << indent << "\t{\n" << indent << "\t\tOFFSET";
    for (int axis = 0; axis < 3; ++axis) {
      out << ' ';
      WriteNumber(out, tip[axis]);
    }
    out << "\n" << indent << "\t}\n";
  }
  out << indent << "}\n";
}

}  // namespace

Skeleton ParseBvh(std::string_view text, const std::string& name, FrameWindow keep, size_t* file_frames) {
  Tokens tokens(text, name);
  if (tokens.Done()) throw IoError(name, "", "the file is empty");
  tokens.Expect("HIERARCHY");
  Skeleton skeleton;
  while (true) {
    const std::string_view word = tokens.Next("ROOT or MOTION");
    if (word == "ROOT") {
      ParseJoint(tokens, skeleton, -1, tokens.RestOfLine(), 0);
    } else if (word == "MOTION") {
      break;
    } else {
      tokens.Fail("expected ROOT or MOTION, found '" + std::string(word) + "'");
    }
  }
  if (skeleton.joints.empty()) tokens.Fail("the hierarchy has no ROOT");
  tokens.Expect("Frames:");
  const double frames = tokens.Number("the frame count");
  if (frames < 0 || frames != std::floor(frames) || frames > 1e9) {
    tokens.Fail("the frame count must be a whole number");
  }
  tokens.Expect("Frame");
  tokens.Expect("Time:");
  skeleton.frame_time = tokens.Number("the frame time");
  if (skeleton.frame_time < 0) tokens.Fail("the frame time is negative");
  const auto declared = static_cast<size_t>(frames);
  const size_t channels = skeleton.NumChannels();
  skeleton.num_frames = keep.KeptOf(declared);
  // Never trust the count for the allocation: a value takes at least 2 bytes of text.
  skeleton.motion.reserve(std::min(skeleton.num_frames * channels, text.size() / 2));
  for (size_t t = 0; channels > 0 && t < declared; ++t) {  // no channels: no values to read
    const bool kept = keep.Holds(t);
    for (size_t c = 0; c < channels; ++c) {
      double v = 0.0;
      if (!tokens.NextNumber("a motion value", &v)) {
        tokens.FailAtLastToken("truncated: the motion ends after " + std::to_string(t) + " whole frames of the " +
                               std::to_string(declared) + " declared");
      }
      if (kept) skeleton.motion.push_back(v);
    }
  }
  if (!tokens.Done()) tokens.Fail("more motion values than the declared frames hold");
  if (file_frames != nullptr) *file_frames = declared;
  return skeleton;
}

Skeleton ReadBvh(const std::string& path, FrameWindow keep, size_t* file_frames) {
  const FileBytes file(path);
  return ParseBvh(file.text(), path, keep, file_frames);
}

void WriteBvh(std::ostream& out, const Skeleton& skeleton) {
  std::vector<std::vector<int>> children(skeleton.joints.size());
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (skeleton.joints[j].parent >= 0) children[skeleton.joints[j].parent].push_back(static_cast<int>(j));
  }
  out << "HIERARCHY\n";
  // The file lists joints depth first, and its motion rows follow that order, whatever order
  // the skeleton keeps them in.
  std::vector<int> written;
  for (size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (skeleton.joints[j].parent < 0) WriteJoint(out, skeleton, children, static_cast<int>(j), 0, written);
  }
  out << "MOTION\nFrames: " << skeleton.num_frames << "\nFrame Time: ";
  WriteNumber(out, skeleton.frame_time);
  out << "\n";
  const size_t channels = skeleton.NumChannels();
  const std::vector<size_t> starts = skeleton.ChannelStarts();
  for (size_t t = 0; t < skeleton.num_frames; ++t) {
    bool first = true;
    for (const int j : written) {
      for (size_t c = 0; c < skeleton.joints[j].channels.size(); ++c) {
        if (!first) out << ' ';
        first = false;
        WriteNumber(out, skeleton.motion[t * channels + starts[j] + c]);
      }
    }
    out << "\n";
  }
}

}  // namespace mocap
