// BVH parser: one pass over the text, tokens are string_views into it, numbers read with
// std::from_chars; nothing is allocated per token.

#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "gmi/bvh/document.hpp"
#include "gmi/core/charconv.hpp"
#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/limits.hpp"

namespace gmi::bvh {
namespace {

constexpr int kMaxDepth = 1000;  // deeper nesting is rejected instead of overflowing the stack

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;  // longer tokens are cut, so one bad line cannot flood a message
  // Control bytes (a NUL would cut the message) shown as \xNN.
  std::string r = "'" + printable(s.substr(0, kMax));
  if (s.size() > kMax) r.append("...");
  r.push_back('\'');
  return r;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  Document run() {
    Document doc;
    const Token first = token();
    if (first.text.empty()) error(first.line, "empty file", "HIERARCHY");
    if (first.text != "HIERARCHY") error(first.line, "found " + quoted(first.text), "HIERARCHY");
    const Token root = token();
    if (root.text != "ROOT") error(root.line, found(root), "ROOT");
    parse_joint(doc, -1, root.line, 0);
    const Token motion = token();
    if (motion.text == "ROOT" || motion.text == "JOINT")
      error(motion.line, "a second " + std::string(motion.text) + " after the ROOT's closing '}'",
            "MOTION (gmi reads files with one ROOT)");
    if (motion.text != "MOTION") error(motion.line, found(motion), "MOTION");
    parse_motion(doc);
    return doc;
  }

 private:
  struct Token {
    std::string_view text;  // empty at end of text
    long line;
  };

  [[noreturn]] void error(long line, const std::string& what, const std::string& expected) const {
    fail(at(source_, line), expected.empty() ? what : what + "; expected " + expected);
  }
  static std::string found(const Token& t) {
    return t.text.empty() ? std::string("unexpected end of file") : "found " + quoted(t.text);
  }

  void skip_ws() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
      } else if (!is_space(c)) {
        return;
      }
      ++pos_;
    }
  }

  Token token() {
    skip_ws();
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '\n') ++pos_;
    if (start == text_.size()) return {{}, last_line()};
    return {text_.substr(start, pos_ - start), line_};
  }

  // Number of the last line (a final line end does not start a new line); 1 for empty text.
  long last_line() const {
    long n = 1;
    for (std::size_t i = 0; i + 1 < text_.size(); ++i) n += text_[i] == '\n' ? 1 : 0;
    return n;
  }

  // The rest of the current line without surrounding blanks (the line end is not consumed).
  std::string_view rest_of_line() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
    std::size_t end = pos_;
    while (end < text_.size() && text_[end] != '\n') ++end;
    std::size_t stop = end;
    while (stop > pos_ && is_space(text_[stop - 1])) --stop;
    std::string_view r = text_.substr(pos_, stop - pos_);
    pos_ = end;
    return r;
  }

  // Parses one number token. `what` describes the value for messages ("OFFSET x of joint 'Hips'").
  double number(const Token& t, const std::string& what) const {
    if (t.text.empty()) error(t.line, "unexpected end of file", "a number (" + what + ")");
    double v = 0;
    if (!parse_double(t.text.data(), t.text.data() + t.text.size(), v))
      error(t.line, "found " + quoted(t.text), "a number (" + what + ")");
    if (!std::isfinite(v))
      error(t.line, "found " + quoted(t.text), "a finite number (" + what + "), not NaN or inf");
    return v;
  }

  // Reads a whole token [b, e) as a double; false if it is not exactly one number. NaN and inf
  // are read (and rejected by the callers with their own message).
  static bool parse_double(const char* b, const char* e, double& v) {
    if (b != e && *b == '+') ++b;
    if (b == e) return false;
    const auto r = gmi::from_chars(b, e, v);
    if (r.ec == std::errc::result_out_of_range) {
      v = INFINITY;  // reported as not finite
      return r.ptr == e;
    }
    return r.ec == std::errc() && r.ptr == e;
  }

  void expect(std::string_view keyword, const std::string& context) {
    const Token t = token();
    if (t.text != keyword) error(t.line, found(t) + " " + context, quoted(keyword));
  }

  void parse_joint(Document& doc, int parent, long open_line, int depth) {
    if (depth > kMaxDepth) error(open_line, "joints nested too deeply", "at most 1000 levels");
    std::string_view name = rest_of_line();
    bool brace_on_line = false;
    if (!name.empty() && name.back() == '{') {  // "JOINT Spine {"
      brace_on_line = true;
      name.remove_suffix(1);
      while (!name.empty() && is_space(name.back())) name.remove_suffix(1);
    }
    if (name.empty())
      error(open_line, parent < 0 ? "ROOT without a name" : "JOINT without a name",
            "a joint name after the keyword");
    const auto dup = names_.find(name);
    if (dup != names_.end())
      error(open_line, "duplicate joint name " + quoted(name),
            "a name not used before (first used at line " + std::to_string(dup->second) + ")");
    names_.emplace(name, open_line);

    const int index = static_cast<int>(doc.joints.size());
    doc.joints.emplace_back();
    doc.joints[index].name = std::string(name);
    doc.joints[index].parent = parent;
    const std::string ctx =
        "in joint " + quoted(name) + " (line " + std::to_string(open_line) + ")";
    if (!brace_on_line) expect("{", "after the joint name " + ctx);

    bool have_offset = false, have_channels = false;
    for (;;) {
      const Token t = token();
      if (t.text == "OFFSET") {
        if (have_offset) error(t.line, "second OFFSET " + ctx, "one OFFSET per joint");
        for (int k = 0; k < 3; ++k)
          doc.joints[index].offset[k] =
              number(token(), std::string("OFFSET ") + "xyz"[k] + " of joint " + quoted(name));
        have_offset = true;
      } else if (t.text == "CHANNELS") {
        if (have_channels) error(t.line, "second CHANNELS " + ctx, "one CHANNELS per joint");
        parse_channels(doc.joints[index], ctx);
        have_channels = true;
      } else if (t.text == "JOINT") {
        if (!have_offset) error(t.line, "JOINT before the OFFSET " + ctx, "OFFSET first");
        parse_joint(doc, index, t.line, depth + 1);
      } else if (t.text == "End") {
        parse_end_site(doc.joints[index], t.line, ctx);
      } else if (t.text == "}") {
        if (!have_offset) error(t.line, "joint " + quoted(name) + " has no OFFSET", "OFFSET x y z");
        return;
      } else if (t.text.empty()) {
        error(t.line, "unexpected end of file " + ctx + " (file truncated?)", "'}'");
      } else {
        error(t.line, "found " + quoted(t.text) + " " + ctx,
              "OFFSET, CHANNELS, JOINT, End Site or '}'");
      }
    }
  }

  void parse_channels(Joint& joint, const std::string& ctx) {
    const Token n = token();
    int count = -1;
    const auto r = std::from_chars(n.text.data(), n.text.data() + n.text.size(), count);
    if (n.text.empty() || r.ec != std::errc() || r.ptr != n.text.data() + n.text.size() ||
        count < 0 || count > 6)
      error(n.line, found(n) + " as the channel count " + ctx, "an integer from 0 to 6");
    joint.channels.reserve(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) {
      const Token c = token();
      const auto type = parse_channel(c.text);
      if (!type) {
        if (c.text.empty()) error(c.line, "unexpected end of file in CHANNELS " + ctx, "a channel");
        error(c.line, "unknown channel " + quoted(c.text) + " " + ctx,
              "one of Xposition Yposition Zposition Xrotation Yrotation Zrotation (" +
                  std::to_string(count) + " channels announced)");
      }
      for (ChannelType seen : joint.channels)
        if (seen == *type)
          error(c.line, "channel " + std::string(to_string(*type)) + " listed twice " + ctx,
                "each channel at most once");
      joint.channels.push_back(*type);
    }
  }

  void parse_end_site(Joint& joint, long line, const std::string& ctx) {
    std::string_view rest = rest_of_line();
    bool brace_on_line = false;
    if (!rest.empty() && rest.back() == '{') {
      brace_on_line = true;
      rest.remove_suffix(1);
      while (!rest.empty() && is_space(rest.back())) rest.remove_suffix(1);
    }
    if (rest != "Site") error(line, "found 'End " + std::string(rest) + "' " + ctx, "'End Site'");
    if (joint.has_end_site) error(line, "second End Site " + ctx, "at most one End Site per joint");
    if (!brace_on_line) expect("{", "after End Site " + ctx);
    expect("OFFSET", "in the End Site " + ctx);
    for (int k = 0; k < 3; ++k)
      joint.end_site[k] = number(token(), std::string("End Site OFFSET ") + "xyz"[k] + " " + ctx);
    expect("}", "closing the End Site " + ctx);
    joint.has_end_site = true;
  }

  void parse_motion(Document& doc) {
    int channels = 0;
    for (Joint& j : doc.joints) {
      j.first_channel = channels;
      channels += static_cast<int>(j.channels.size());
    }

    const Token frames_kw = token();
    if (frames_kw.text != "Frames:")
      error(frames_kw.line, found(frames_kw) + " after MOTION", "'Frames: N'");
    const Token n = token();
    long long declared = -1;
    const auto r = std::from_chars(n.text.data(), n.text.data() + n.text.size(), declared);
    if (n.text.empty() || r.ec != std::errc() || r.ptr != n.text.data() + n.text.size() ||
        declared < 0 || declared > 100'000'000)
      error(n.line, found(n) + " as the frame count",
            "a whole number from 0 to 100000000 after 'Frames:'");
    const long frames_line = n.line;

    const Token frame_kw = token();
    const Token time_kw = token();
    if (frame_kw.text != "Frame" || time_kw.text != "Time:")
      error(frame_kw.line, found(frame_kw) + " after the frame count", "'Frame Time: seconds'");
    const Token t = token();
    doc.frame_time = number(t, "seconds per frame after 'Frame Time:'");
    if (!(doc.frame_time >= limits::kMinFrameTime && doc.frame_time <= limits::kMaxFrameTime))
      error(t.line, "frame time " + quoted(t.text),
            "a positive number of seconds, 0.00001 to 60 (100000 fps to one frame a minute)");
    const std::string_view tail = rest_of_line();
    if (!tail.empty())
      error(t.line, "found " + quoted(tail) + " after the frame time", "end of line");

    // No row can be shorter than 2 bytes per channel, which bounds the rows a file can hold even
    // when 'Frames:' lies.
    const std::size_t remaining = text_.size() - pos_;
    long long rows = declared;
    if (channels > 0)
      rows = std::min<long long>(declared, static_cast<long long>(remaining / (2 * channels)) + 1);
    doc.frames.resize(static_cast<Eigen::Index>(rows), channels);

    long long frame = 0;
    const char* const end = text_.data() + text_.size();
    const char* p = text_.data() + pos_;
    if (p < end && *p == '\n') {
      ++p;
      ++line_;
    }
    while (p < end) {
      const char* eol =
          static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      if (!eol) eol = end;
      const long line = line_;
      while (p < eol && is_space(*p)) ++p;
      if (p < eol) {
        if (frame >= declared)
          error(line,
                "frame line " + std::to_string(frame + 1) + " but 'Frames: " +
                    std::to_string(declared) + "' (line " + std::to_string(frames_line) + ")",
                "exactly " + std::to_string(declared) + " frame lines");
        double* row = doc.frames.data() + frame * channels;
        int col = 0;
        while (p < eol) {
          const char* b = p;
          while (p < eol && !is_space(*p)) ++p;
          if (col >= channels) {
            error(line,
                  "frame " + std::to_string(frame) + " has " +
                      std::to_string(count_numbers(b, eol) + col) + " numbers",
                  std::to_string(channels) + " (one per channel)");
          }
          double v;
          if (!parse_double(b, p, v))
            error(line,
                  "found " + quoted(std::string_view(b, static_cast<std::size_t>(p - b))) +
                      " in frame " + std::to_string(frame) + ", channel " + channel_name(doc, col),
                  "a number");
          if (!std::isfinite(v))
            error(line,
                  "found " + quoted(std::string_view(b, static_cast<std::size_t>(p - b))) +
                      " in frame " + std::to_string(frame) + ", channel " + channel_name(doc, col),
                  "a finite number, not NaN or inf");
          row[col++] = v;
          while (p < eol && is_space(*p)) ++p;
        }
        if (col < channels)
          error(line,
                "frame " + std::to_string(frame) + " has " + std::to_string(col) + " numbers" +
                    (eol == end ? " (file truncated?)" : ""),
                std::to_string(channels) + " (one per channel)");
        ++frame;
      }
      p = eol;
      if (p < end) {
        ++p;
        ++line_;
      }
    }
    if (frame != declared)
      error(frames_line,
            "'Frames: " + std::to_string(declared) + "' but the file has " + std::to_string(frame) +
                " frame lines (file truncated?)",
            "the frame count to match the data");
  }

  // Number of blank-separated tokens in [p, e).
  static long count_numbers(const char* p, const char* e) {
    long n = 0;
    while (p < e) {
      while (p < e && is_space(*p)) ++p;
      if (p == e) break;
      ++n;
      while (p < e && !is_space(*p)) ++p;
    }
    return n;
  }

  // "Hips.Zrotation" for column `col`.
  static std::string channel_name(const Document& doc, int col) {
    for (const Joint& j : doc.joints) {
      const int k = col - j.first_channel;
      if (k >= 0 && k < static_cast<int>(j.channels.size()))
        return j.name + "." + std::string(to_string(j.channels[static_cast<std::size_t>(k)]));
    }
    return std::to_string(col);
  }

  std::string_view text_;
  const std::string& source_;
  std::size_t pos_ = 0;
  long line_ = 1;
  std::unordered_map<std::string_view, long> names_;  // joint name -> line where it appears
};

}  // namespace

Document parse(std::string_view text, const std::string& source) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte order mark
  return Parser(text, source).run();
}

Document read(const std::filesystem::path& path) {
  const FileBytes bytes(path);  // mapped from 64 KiB up: no copy of the text
  return parse(bytes.view(), path.string());
}

}  // namespace gmi::bvh
