// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: Kinema contributors
// The BVH reader: a tokeniser that knows its line and column, the HIERARCHY read without recursion
// (a hostile file cannot exhaust the stack), and the MOTION read line by line so that a frame with
// a number too few or too many is caught where it happens rather than shifting every later frame.
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

#include <fast_float/fast_float.h>

#include "kinema/core/file.h"
#include "kinema/mocap/bvh.h"

namespace kinema::mocap {
namespace {

bool space(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

bool same_word(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
    if (lower(a[i]) != lower(b[i])) return false;
  }
  return true;
}

std::string in_quotes(std::string_view s) {
  std::string q = "\"";
  q.append(s.substr(0, 40));
  if (s.size() > 40) q += "...";
  return q + "\"";
}

struct Token {
  std::string_view text;  // empty at the end of the file
  int line = 0;
  int column = 0;
};

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  Token next() noexcept {
    skip_space();
    Token t{{}, line_, column()};
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !space(text_[pos_])) ++pos_;
    t.text = text_.substr(start, pos_ - start);
    return t;
  }

  [[nodiscard]] std::size_t position() const noexcept { return pos_; }
  void skip_space() noexcept {
    while (pos_ < text_.size() && space(text_[pos_])) {
      if (text_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
      ++pos_;
    }
  }
  /// Skips spaces and tabs on this line only; true when the line (or the file) ends there.
  bool rest_of_line_empty() noexcept {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\r')) ++pos_;
    return pos_ >= text_.size() || text_[pos_] == '\n';
  }
  [[nodiscard]] int line() const noexcept { return line_; }
  [[nodiscard]] int column() const noexcept { return static_cast<int>(pos_ - line_start_) + 1; }
  [[nodiscard]] std::string_view text() const noexcept { return text_; }
  [[nodiscard]] std::size_t remaining() const noexcept { return text_.size() - pos_; }

  /// Moves to the start of the next line; false at the end of the file.
  bool next_line() noexcept {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ >= text_.size()) return false;
    ++pos_;
    ++line_;
    line_start_ = pos_;
    return true;
  }
  void set(std::size_t pos) noexcept { pos_ = pos; }

  [[nodiscard]] tl::unexpected<Error> error(int line, int column, const std::string& what) const {
    return fail(source_ + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what);
  }
  [[nodiscard]] tl::unexpected<Error> error(const Token& t, const std::string& what) const { return error(t.line, t.column, what); }

 private:
  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
};

// A number token, whole (a "1.5x" is not a number).
bool parse_number(std::string_view s, double& out) noexcept {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;
  const auto r = fast_float::from_chars(first, last, out);
  return r.ec == std::errc() && r.ptr == last;
}

Result<double> number(Lexer& lex, const char* what) {
  const Token t = lex.next();
  if (t.text.empty()) return lex.error(t, std::string("the file ends where ") + what + " was expected");
  double v = 0.0;
  if (!parse_number(t.text, v)) return lex.error(t, std::string(what) + ": expected a number, found " + in_quotes(t.text));
  if (!std::isfinite(v)) return lex.error(t, std::string(what) + ": " + in_quotes(t.text) + " is not a finite number");
  return v;
}

std::optional<BvhChannel> channel_from_string(std::string_view s) noexcept {
  static constexpr BvhChannel all[] = {BvhChannel::Xposition, BvhChannel::Yposition, BvhChannel::Zposition,
                                       BvhChannel::Xrotation, BvhChannel::Yrotation, BvhChannel::Zrotation};
  for (const BvhChannel c : all) {
    if (same_word(s, to_string(c))) return c;
  }
  return std::nullopt;
}

// "Frames:" N, or "Frames:N"; "Frame Time:" t, or "Frame" "Time:t" (t: the label's token, read).
Result<double> labelled_number(Lexer& lex, const Token& t, std::string_view label, const char* what) {
  if (t.text.size() > label.size() && same_word(t.text.substr(0, label.size()), label)) {
    double v = 0.0;
    const std::string_view rest = t.text.substr(label.size());
    if (!parse_number(rest, v) || !std::isfinite(v)) {
      return lex.error(t.line, t.column + static_cast<int>(label.size()), std::string(what) + ": expected a number, found " + in_quotes(rest));
    }
    return v;
  }
  if (!same_word(t.text, label)) return lex.error(t, "expected " + std::string(label) + ", found " + (t.text.empty() ? "the end of the file" : in_quotes(t.text)));
  return number(lex, what);
}

std::string unique_name(const std::vector<BvhJoint>& joints, std::string name) {
  const auto taken = [&](const std::string& n) {
    for (const BvhJoint& j : joints) {
      if (j.name == n) return true;
    }
    return false;
  };
  if (!taken(name)) return name;
  for (int k = 2;; ++k) {
    std::string candidate = name + std::to_string(k);
    if (!taken(candidate)) return candidate;
  }
}

// The HIERARCHY section, up to and including the MOTION keyword.
Status read_hierarchy(Lexer& lex, Bvh& bvh) {
  const Token head = lex.next();
  if (!same_word(head.text, "HIERARCHY")) {
    return lex.error(head, "expected HIERARCHY at the start of a BVH file, found " + (head.text.empty() ? std::string("nothing") : in_quotes(head.text)));
  }
  std::vector<int> open;             // joints whose braces are open, innermost last
  std::vector<char> has_offset;      // per joint
  std::vector<char> has_channels;
  const auto begin_joint = [&](const Token& at, int parent, bool end_site) -> Status {
    BvhJoint j;
    j.parent = parent;
    j.end_site = end_site;
    j.line = at.line;
    if (end_site) {
      const Token site = lex.next();
      if (!same_word(site.text, "Site")) return lex.error(site, "expected \"Site\" after \"End\", found " + in_quotes(site.text));
      j.name = unique_name(bvh.joints, bvh.joints[static_cast<std::size_t>(parent)].name + "_End");
    } else {
      const Token name = lex.next();
      if (name.text.empty() || name.text == "{" || name.text == "}") {
        return lex.error(name, "expected the joint's name after " + std::string(at.text) + ", found " +
                                   (name.text.empty() ? std::string("the end of the file") : in_quotes(name.text)));
      }
      for (const BvhJoint& other : bvh.joints) {
        if (other.name == name.text) {
          return lex.error(name, "joint name " + in_quotes(name.text) + " is used twice (first on line " + std::to_string(other.line) + ")");
        }
      }
      j.name = std::string(name.text);
    }
    const Token brace = lex.next();
    if (brace.text != "{") return lex.error(brace, "expected \"{\" after " + in_quotes(j.name) + ", found " + (brace.text.empty() ? std::string("the end of the file") : in_quotes(brace.text)));
    if (bvh.joints.size() >= 100000) return lex.error(at, "more than 100000 joints");
    bvh.joints.push_back(std::move(j));
    has_offset.push_back(0);
    has_channels.push_back(0);
    open.push_back(static_cast<int>(bvh.joints.size() - 1));
    return {};
  };
  for (;;) {
    const Token t = lex.next();
    if (t.text.empty()) {
      if (!open.empty()) return lex.error(t, "the file ends inside joint " + in_quotes(bvh.joints[static_cast<std::size_t>(open.back())].name) + " (a missing \"}\")");
      return lex.error(t, "the file ends before MOTION");
    }
    if (open.empty()) {
      if (same_word(t.text, "ROOT")) {
        if (auto ok = begin_joint(t, -1, false); !ok) return ok;
        continue;
      }
      if (same_word(t.text, "MOTION")) {
        if (bvh.joints.empty()) return lex.error(t, "MOTION before any ROOT: the file has no joints");
        return {};
      }
      return lex.error(t, "expected ROOT or MOTION, found " + in_quotes(t.text));
    }
    const int current = open.back();
    BvhJoint& joint = bvh.joints[static_cast<std::size_t>(current)];
    const std::string where = (joint.end_site ? "End Site of " + in_quotes(bvh.joints[static_cast<std::size_t>(joint.parent)].name) : "joint " + in_quotes(joint.name));
    if (same_word(t.text, "OFFSET")) {
      if (has_offset[static_cast<std::size_t>(current)]) return lex.error(t, where + " has a second OFFSET");
      glm::dvec3 o;
      for (int k = 0; k < 3; ++k) {
        auto v = number(lex, "OFFSET");
        if (!v) return tl::unexpected(v.error());
        o[k] = *v;
      }
      bvh.joints[static_cast<std::size_t>(current)].offset = o;
      has_offset[static_cast<std::size_t>(current)] = 1;
    } else if (same_word(t.text, "CHANNELS")) {
      if (joint.end_site) return lex.error(t, "an End Site has no CHANNELS (" + where + ")");
      if (has_channels[static_cast<std::size_t>(current)]) return lex.error(t, where + " has a second CHANNELS line");
      const Token count = lex.next();
      double n = 0.0;
      if (!parse_number(count.text, n) || n != std::floor(n) || n < 0.0 || n > 6.0) {
        return lex.error(count, "CHANNELS: expected a count from 0 to 6, found " + in_quotes(count.text));
      }
      std::vector<BvhChannel> channels;
      for (int k = 0; k < static_cast<int>(n); ++k) {
        const Token c = lex.next();
        const auto channel = channel_from_string(c.text);
        if (!channel) {
          return lex.error(c, "CHANNELS: " + (c.text.empty() ? std::string("the file ends") : in_quotes(c.text) + " is not a channel") +
                                  " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation; " + std::to_string(static_cast<int>(n)) +
                                  " were announced)");
        }
        for (const BvhChannel seen : channels) {
          if (seen == *channel) return lex.error(c, "CHANNELS: " + in_quotes(c.text) + " appears twice");
        }
        channels.push_back(*channel);
      }
      bvh.joints[static_cast<std::size_t>(current)].channels = std::move(channels);
      has_channels[static_cast<std::size_t>(current)] = 1;
    } else if (same_word(t.text, "JOINT") || same_word(t.text, "End")) {
      if (joint.end_site) return lex.error(t, "an End Site has no children (" + where + ")");
      if (auto ok = begin_joint(t, current, same_word(t.text, "End")); !ok) return ok;
    } else if (t.text == "}") {
      if (!has_offset[static_cast<std::size_t>(current)]) return lex.error(t, where + " has no OFFSET");
      open.pop_back();
    } else if (same_word(t.text, "ROOT") || same_word(t.text, "MOTION")) {
      return lex.error(t, in_quotes(t.text) + " inside " + where + " (a missing \"}\")");
    } else {
      return lex.error(t, "expected OFFSET, CHANNELS, JOINT, End Site or \"}\" in " + where + ", found " + in_quotes(t.text));
    }
  }
}

Status read_motion(Lexer& lex, Bvh& bvh) {
  const Token frames_at = lex.next();
  auto frames = labelled_number(lex, frames_at, "Frames:", "Frames");
  if (!frames) return tl::unexpected(frames.error());
  if (*frames != std::floor(*frames) || *frames < 1.0) {
    return lex.error(frames_at, "Frames: expected a whole number of frames of at least 1, found " + std::to_string(*frames));
  }
  const Token time_at = lex.next();
  if (!same_word(time_at.text, "Frame")) {
    return lex.error(time_at, "expected \"Frame Time:\", found " + (time_at.text.empty() ? std::string("the end of the file") : in_quotes(time_at.text)));
  }
  auto frame_time = labelled_number(lex, lex.next(), "Time:", "Frame Time");
  if (!frame_time) return tl::unexpected(frame_time.error());
  if (!(*frame_time > 0.0)) return lex.error(time_at, "Frame Time: must be above 0 seconds, found " + std::to_string(*frame_time));
  const std::size_t per_frame = bvh.channel_count;
  // Each number takes at least a byte: a count the file cannot hold is refused before anything is
  // allocated for it.
  if (*frames > 1e12 || *frames * static_cast<double>(per_frame) > static_cast<double>(lex.remaining())) {
    return lex.error(frames_at, "Frames: " + std::to_string(static_cast<long long>(*frames)) + " frames of " + std::to_string(per_frame) +
                                    " numbers cannot fit in the " + std::to_string(lex.remaining()) + " bytes that follow");
  }
  bvh.frame_count = static_cast<std::size_t>(*frames);
  bvh.frame_time = *frame_time;
  if (!lex.rest_of_line_empty()) return lex.error(lex.line(), lex.column(), "unexpected text after the frame time");
  bvh.motion.resize(bvh.frame_count * per_frame);
  double* out = bvh.motion.data();
  const std::string_view text = lex.text();
  std::size_t frame = 0;
  while (per_frame > 0 && frame < bvh.frame_count) {
    if (!lex.next_line()) {
      return lex.error(lex.line(), lex.column(),
                       "the file ends after " + std::to_string(frame) + " of the " + std::to_string(bvh.frame_count) + " frames that Frames: announced");
    }
    if (lex.rest_of_line_empty()) continue;  // a blank line
    std::size_t count = 0;
    for (;;) {
      if (lex.rest_of_line_empty()) break;
      const std::size_t start = lex.position();
      const int column = lex.column();
      std::size_t end = start;
      while (end < text.size() && !space(text[end])) ++end;
      const std::string_view token = text.substr(start, end - start);
      if (count == per_frame) {
        return lex.error(lex.line(), column, "frame " + std::to_string(frame) + " has more than the " + std::to_string(per_frame) + " numbers its channels need");
      }
      double v = 0.0;
      if (!parse_number(token, v)) return lex.error(lex.line(), column, "frame " + std::to_string(frame) + ": expected a number, found " + in_quotes(token));
      if (!std::isfinite(v)) return lex.error(lex.line(), column, "frame " + std::to_string(frame) + ": " + in_quotes(token) + " is not a finite number");
      out[frame * per_frame + count++] = v;
      lex.set(end);
    }
    if (count < per_frame) {
      return lex.error(lex.line(), lex.column(),
                       "frame " + std::to_string(frame) + " has " + std::to_string(count) + " numbers; its channels need " + std::to_string(per_frame));
    }
    ++frame;
  }
  lex.skip_space();
  if (lex.remaining() > 0) {
    return lex.error(lex.line(), lex.column(), "more frames than the " + std::to_string(bvh.frame_count) + " that Frames: announced");
  }
  return {};
}

}  // namespace

const char* to_string(BvhChannel c) noexcept {
  switch (c) {
    case BvhChannel::Xposition: return "Xposition";
    case BvhChannel::Yposition: return "Yposition";
    case BvhChannel::Zposition: return "Zposition";
    case BvhChannel::Xrotation: return "Xrotation";
    case BvhChannel::Yrotation: return "Yrotation";
    case BvhChannel::Zrotation: return "Zrotation";
  }
  return "?";
}

Result<Bvh> parse_bvh(std::string_view text, const std::string& source) {
  Bvh bvh;
  Lexer lex(text, source);
  if (auto ok = read_hierarchy(lex, bvh); !ok) return tl::unexpected(ok.error());
  bvh.first_channel.resize(bvh.joints.size());
  for (std::size_t i = 0; i < bvh.joints.size(); ++i) {
    bvh.first_channel[i] = bvh.channel_count;
    bvh.channel_count += bvh.joints[i].channels.size();
  }
  if (auto ok = read_motion(lex, bvh); !ok) return tl::unexpected(ok.error());
  return bvh;
}

Result<Bvh> read_bvh(const std::string& path) {
  auto bytes = read_whole_file(path);
  if (!bytes) return tl::unexpected(bytes.error());
  return parse_bvh(*bytes, path);
}

}  // namespace kinema::mocap
