// BVH reader and writer. The reader is a hand-written lexer over the whole file in memory that
// tracks line and column, so every error can say where it is (docs/ARCHITECTURE.md, Errors).

#include "toonamp/io/bvh.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "failure.h"
#include "toonamp/io/file.h"

namespace toonamp::io {

using detail::ParseError;

namespace {

constexpr int kMaxDepth = 512;  // deeper nesting is refused rather than risking the stack
constexpr long long kMaxFrames = 100'000'000;

struct Token {
  std::string_view text;
  std::uint32_t line = 0;
  std::uint32_t column = 0;
  bool empty() const { return text.empty(); }
  bool is(std::string_view s) const { return text == s; }
};

// A token as it should appear in a message: quoted, shortened, non-printable bytes as '?'.
std::string show(std::string_view s) {
  std::string out = "'";
  for (size_t i = 0; i < s.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (s.size() > 40) out += "...";
  return out + "'";
}

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  // The next token, crossing line breaks; empty at the end of the file.
  Token next() {
    for (;;) {
      skip_blanks();
      if (!newline()) break;
    }
    return take();
  }

  // The next token if it is on the current line; empty (nothing consumed) otherwise.
  Token next_on_line() {
    skip_blanks();
    if (pos_ >= text_.size() || text_[pos_] == '\n' || text_[pos_] == '\r') return {};
    return take();
  }

  const std::string& file() const { return file_; }

  // A zero-width token at the current position (for "missing something here" errors).
  Token here() const { return {{}, line_, column()}; }

  [[noreturn]] void fail(const Token& at, const std::string& message) const {
    throw ParseError(file_, at.line, at.column, message);
  }

 private:
  static bool blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }
  std::uint32_t column() const { return static_cast<std::uint32_t>(pos_ - line_start_ + 1); }

  void skip_blanks() {
    while (pos_ < text_.size() && blank(text_[pos_])) ++pos_;
  }
  // Consumes one line break (LF, CRLF or a lone CR) if there is one.
  bool newline() {
    if (pos_ >= text_.size()) return false;
    if (text_[pos_] == '\r') {
      ++pos_;
      if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
    } else if (text_[pos_] == '\n') {
      ++pos_;
    } else {
      return false;
    }
    ++line_;
    line_start_ = pos_;
    return true;
  }
  Token take() {
    Token t{{}, line_, column()};
    if (pos_ >= text_.size()) return t;
    const size_t start = pos_;
    if (text_[pos_] == '{' || text_[pos_] == '}') {
      ++pos_;
    } else {
      while (pos_ < text_.size()) {
        const char c = text_[pos_];
        if (blank(c) || c == '\n' || c == '\r' || c == '{' || c == '}') break;
        ++pos_;
      }
    }
    t.text = text_.substr(start, pos_ - start);
    return t;
  }

  std::string_view text_;
  const std::string& file_;
  size_t pos_ = 0;
  size_t line_start_ = 0;
  std::uint32_t line_ = 1;
};

template <typename T>
bool parse_number(std::string_view s, T& out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  const auto r = std::from_chars(s.data(), end, out);
  if (r.ec != std::errc() || r.ptr != end) return false;
  if constexpr (std::is_floating_point_v<T>) return std::isfinite(out);
  return true;
}

bool channel_from_name(std::string_view s, Channel& out) {
  static constexpr std::string_view names[] = {"Xposition", "Yposition", "Zposition",
                                               "Xrotation", "Yrotation", "Zrotation"};
  for (int i = 0; i < 6; ++i)
    if (s == names[i]) {
      out = static_cast<Channel>(i);
      return true;
    }
  return false;
}

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : lex_(text, file) {}

  Bvh run() {
    const Token head = lex_.next();
    if (!head.is("HIERARCHY"))
      lex_.fail(head, head.empty() ? "the file is empty; a BVH file starts with HIERARCHY"
                                   : "expected HIERARCHY at the start of a BVH file, found " +
                                         show(head.text));
    Token tok;
    for (;;) {
      tok = lex_.next();
      if (tok.is("ROOT")) {
        parse_joint(-1, tok, 0);
      } else if (tok.is("MOTION")) {
        break;
      } else if (tok.empty()) {
        lex_.fail(tok, "the file ends without a MOTION section");
      } else if (tok.is("}")) {
        lex_.fail(tok, "unbalanced braces: '}' closes no joint");
      } else {
        lex_.fail(tok, "expected ROOT or MOTION, found " + show(tok.text));
      }
    }
    if (bvh_.skeleton.joints.empty()) lex_.fail(tok, "MOTION comes before any ROOT joint");
    parse_motion();
    return std::move(bvh_);
  }

 private:
  Token expect_number_token(const Token& after, const char* what) {
    const Token t = lex_.next_on_line();
    if (t.empty()) lex_.fail(lex_.here(), std::string("expected ") + what + " after " + show(after.text));
    return t;
  }
  float read_float(const Token& after, const char* what) {
    const Token t = expect_number_token(after, what);
    float v = 0.f;
    if (!parse_number(t.text, v)) lex_.fail(t, show(t.text) + " is not a number (" + what + ")");
    return v;
  }

  void parse_joint(int parent, const Token& keyword, int depth) {
    if (depth > kMaxDepth) lex_.fail(keyword, "joints nested deeper than 512 levels");
    // The name is the rest of the line up to '{' (names with spaces are kept whole).
    std::string name;
    bool brace = false;
    for (Token t = lex_.next_on_line(); !t.empty(); t = lex_.next_on_line()) {
      if (t.is("{")) {
        brace = true;
        break;
      }
      if (!name.empty()) name += ' ';
      name += t.text;
    }
    if (name.empty()) lex_.fail(keyword, std::string(keyword.text) + " has no name");
    Token open = keyword;
    if (!brace) {
      open = lex_.next();
      if (!open.is("{"))
        lex_.fail(open, "expected '{' after " + std::string(keyword.text) + " " + name +
                            ", found " + (open.empty() ? "the end of the file" : show(open.text)));
    }
    const int index = static_cast<int>(bvh_.skeleton.joints.size());
    Joint joint;
    joint.name = name;
    joint.parent = parent;
    bvh_.skeleton.joints.push_back(joint);
    layout_.push_back({});
    bool has_offset = false, has_channels = false;
    for (;;) {
      const Token t = lex_.next();
      if (t.is("OFFSET")) {
        if (has_offset) lex_.fail(t, "joint '" + name + "' has a second OFFSET");
        glm::vec3 o;
        for (int i = 0; i < 3; ++i) o[i] = read_float(t, "an OFFSET value");
        bvh_.skeleton.joints[index].rest_offset = o;
        has_offset = true;
      } else if (t.is("CHANNELS")) {
        if (has_channels) lex_.fail(t, "joint '" + name + "' has a second CHANNELS line");
        parse_channels(t, name, layout_[index]);
        has_channels = true;
      } else if (t.is("JOINT")) {
        parse_joint(index, t, depth + 1);
      } else if (t.is("End")) {
        const Token site = lex_.next_on_line();
        if (!site.is("Site")) lex_.fail(t, "expected 'End Site'");
        parse_end_site(index, t);
      } else if (t.is("}")) {
        if (!has_offset) lex_.fail(t, "joint '" + name + "' has no OFFSET");
        return;
      } else if (t.empty()) {
        lex_.fail(open, "unbalanced braces: the '{' of joint '" + name +
                            "' is never closed (the file ends first)");
      } else if (t.is("MOTION") || t.is("ROOT")) {
        lex_.fail(t, "unbalanced braces: " + std::string(t.text) + " inside joint '" + name +
                         "' (opened on line " + std::to_string(open.line) + "); a '}' is missing");
      } else {
        lex_.fail(t, "unexpected " + show(t.text) + " in joint '" + name +
                         "'; expected OFFSET, CHANNELS, JOINT, End Site or '}'");
      }
    }
  }

  void parse_channels(const Token& keyword, const std::string& name, JointChannels& jc) {
    const Token count_tok = lex_.next_on_line();
    int count = -1;
    if (count_tok.empty() || !parse_number(count_tok.text, count) || count < 0 || count > 6)
      lex_.fail(count_tok.empty() ? lex_.here() : count_tok,
                "CHANNELS of joint '" + name + "' needs a count from 0 to 6, found " +
                    (count_tok.empty() ? std::string("nothing") : show(count_tok.text)));
    (void)keyword;
    bool seen[6] = {};
    jc.count = static_cast<std::uint8_t>(count);
    for (int c = 0; c < count; ++c) {
      const Token t = lex_.next();
      Channel ch;
      if (!channel_from_name(t.text, ch))
        lex_.fail(t, "joint '" + name + "' declares " + std::to_string(count) +
                         " channels but channel " + std::to_string(c + 1) + " is " +
                         (t.empty() ? std::string("missing") : show(t.text)) +
                         " (expected Xposition ... Zrotation)");
      if (seen[static_cast<int>(ch)])
        lex_.fail(t, "joint '" + name + "' lists " + show(t.text) + " twice");
      seen[static_cast<int>(ch)] = true;
      jc.channels[c] = ch;
    }
  }

  void parse_end_site(int parent, const Token& keyword) {
    const Token open = lex_.next();
    if (!open.is("{")) lex_.fail(open, "expected '{' after End Site");
    const int index = static_cast<int>(bvh_.skeleton.joints.size());
    Joint joint;
    joint.name = bvh_.skeleton.joints[parent].name + "_End";
    joint.parent = parent;
    joint.end_site = true;
    bvh_.skeleton.joints.push_back(joint);
    layout_.push_back({});
    bool has_offset = false;
    for (;;) {
      const Token t = lex_.next();
      if (t.is("OFFSET")) {
        glm::vec3 o;
        for (int i = 0; i < 3; ++i) o[i] = read_float(t, "an OFFSET value");
        bvh_.skeleton.joints[index].rest_offset = o;
        has_offset = true;
      } else if (t.is("}")) {
        if (!has_offset) lex_.fail(t, "End Site has no OFFSET");
        return;
      } else if (t.empty()) {
        lex_.fail(keyword, "unbalanced braces: this End Site is never closed");
      } else {
        lex_.fail(t, "unexpected " + show(t.text) + " in End Site; expected OFFSET or '}'");
      }
    }
  }

  // "Frames: N" or "Frames : N"; `word` is "Frames" or "Time".
  Token after_label(const Token& label, std::string_view word) {
    std::string_view rest = label.text.substr(word.size());
    if (rest == ":") return lex_.next_on_line();
    if (rest.empty()) {
      const Token colon = lex_.next_on_line();
      if (colon.is(":")) return lex_.next_on_line();
      return colon;  // tolerate a missing colon
    }
    if (rest[0] == ':') {
      Token t = label;
      t.text = rest.substr(1);
      t.column += static_cast<std::uint32_t>(word.size() + 1);
      return t;
    }
    return {};
  }

  void parse_motion() {
    const Token frames_label = lex_.next();
    if (frames_label.text.substr(0, 6) != "Frames")
      lex_.fail(frames_label, "expected 'Frames:' after MOTION, found " +
                                  (frames_label.empty() ? std::string("the end of the file")
                                                        : show(frames_label.text)));
    const Token frames_tok = after_label(frames_label, "Frames");
    long long frames = -1;
    if (frames_tok.empty() || !parse_number(frames_tok.text, frames) || frames < 0 ||
        frames > kMaxFrames)
      lex_.fail(frames_tok.empty() ? lex_.here() : frames_tok,
                "'Frames:' needs a whole number of frames (0 to 100000000), found " +
                    (frames_tok.empty() ? std::string("nothing") : show(frames_tok.text)));
    const Token frame_word = lex_.next();
    const Token time_label = frame_word.is("Frame") ? lex_.next_on_line() : Token{};
    if (!frame_word.is("Frame") || time_label.text.substr(0, 4) != "Time")
      lex_.fail(frame_word, "expected 'Frame Time:' after the Frames line, found " +
                                (frame_word.empty() ? std::string("the end of the file")
                                                    : show(frame_word.text)));
    const Token time_tok = after_label(time_label, "Time");
    double frame_time = 0.0;
    if (time_tok.empty() || !parse_number(time_tok.text, frame_time) || !(frame_time > 0.0))
      lex_.fail(time_tok.empty() ? lex_.here() : time_tok,
                "'Frame Time:' needs a positive number of seconds, found " +
                    (time_tok.empty() ? std::string("nothing") : show(time_tok.text)));

    ChannelCurves& curves = bvh_.curves;
    curves.frame_time = frame_time;
    set_layout(curves, std::move(layout_), 0);
    const int channels = curves.channel_count;
    // Reserve gradually: a lying Frames count must not allocate gigabytes up front.
    curves.values.reserve(static_cast<size_t>(std::min<long long>(frames, 1 << 16)) * channels);
    const std::string frames_where = " ('Frames: " + std::to_string(frames) + "' on line " +
                                     std::to_string(frames_label.line) + ")";
    long long read = channels > 0 ? 0 : frames;  // a file without channels has no rows to read
    for (; read < frames; ++read) {
      const Token t = lex_.next();
      if (t.empty())
        lex_.fail(t, "the file ends after " + std::to_string(read) + " frames of " +
                         std::to_string(frames) + frames_where);
      read_row(t, read, "");
    }
    // Rows past the count (a common off-by-one that Assimp and Blender read): every one is read
    // as strictly as the others, and a warning names the first.
    Token t = lex_.next();
    if (!t.empty() && channels == 0)
      lex_.fail(t, "data after the MOTION header, but no joint has channels" + frames_where);
    const std::uint32_t first_extra = t.line;
    for (; !t.empty(); t = lex_.next()) {
      if (read >= kMaxFrames) lex_.fail(t, "more than 100000000 frames");
      read_row(t, read++, frames_where);
    }
    curves.frame_count = static_cast<int>(read);
    if (read > frames) {
      const long long extra = read - frames;
      bvh_.warnings.push_back(
          detail::locate(lex_.file(), first_extra, 0,
                         "warning: " + std::to_string(extra) + (extra == 1 ? " more data row" : " more data rows") +
                             " than 'Frames: " + std::to_string(frames) + "' on line " +
                             std::to_string(frames_label.line) + " says, from this line on; all " +
                             std::to_string(read) + " frames are read"));
    }
  }

  // One data row from its first token `t`: exactly channel_count finite numbers on one line.
  // `beyond` (the Frames line) is said in errors about rows past the count.
  void read_row(Token t, long long frame, const std::string& beyond) {
    ChannelCurves& curves = bvh_.curves;
    const int channels = curves.channel_count;
    const auto which = [&] {
      return "frame " + std::to_string(frame + 1) + (beyond.empty() ? "" : ", past the count" + beyond);
    };
    for (int c = 0; c < channels; ++c) {
      if (c > 0) {
        t = lex_.next_on_line();
        if (t.empty())
          lex_.fail(lex_.here(), which() + " has " + std::to_string(c) + " values, expected " +
                                     std::to_string(channels) + " (too few channels in this row)");
      }
      float v = 0.f;
      if (!parse_number(t.text, v))
        lex_.fail(t, show(t.text) + " is not a finite number (" + which() + ", channel " + channel_label(c) + ")");
      curves.values.push_back(v);
    }
    const Token extra = lex_.next_on_line();
    if (!extra.empty())
      lex_.fail(extra, which() + " has more than " + std::to_string(channels) +
                           " values (too many channels in this row)");
  }

  // "Hips Zrotation" for error messages.
  std::string channel_label(int channel) const {
    const ChannelCurves& c = bvh_.curves;
    for (size_t j = c.layout.size(); j-- > 0;)
      if (channel >= c.first_channel[j] && c.layout[j].count > 0)
        return "'" + bvh_.skeleton.joints[j].name + " " +
               std::string(channel_name(c.layout[j].channels[channel - c.first_channel[j]])) + "'";
    return std::to_string(channel + 1);
  }

  Lexer lex_;
  Bvh bvh_;
  std::vector<JointChannels> layout_;
};

// Shortest text that reads back to the same value.
template <typename T>
void append_number(std::string& out, T v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void write_joint(std::string& out, const Skeleton& s, const ChannelCurves& c,
                 const std::vector<std::vector<int>>& children, int j, int depth,
                 std::vector<int>& order) {
  const std::string indent(static_cast<size_t>(depth), '\t');
  const Joint& joint = s.joints[j];
  if (joint.end_site) {
    out += indent + "End Site\n" + indent + "{\n";
  } else {
    out += indent + (joint.parent < 0 ? "ROOT " : "JOINT ") + joint.name + "\n" + indent + "{\n";
    order.push_back(j);
  }
  out += indent + "\tOFFSET";
  for (int i = 0; i < 3; ++i) {
    out += ' ';
    append_number(out, joint.rest_offset[i]);
  }
  out += '\n';
  if (!joint.end_site) {
    const JointChannels& jc = c.layout[j];
    out += indent + "\tCHANNELS " + std::to_string(jc.count);
    for (int k = 0; k < jc.count; ++k) {
      out += ' ';
      out += channel_name(jc.channels[k]);
    }
    out += '\n';
  }
  for (int child : children[j]) write_joint(out, s, c, children, child, depth + 1, order);
  out += indent + "}\n";
}

}  // namespace

Status parse_bvh(std::string_view text, const std::string& file_name, Bvh& out) {
  return detail::guarded([&] { out = Parser(text, file_name).run(); });
}

Status read_bvh(const std::string& path, Bvh& out) {
  return detail::guarded([&] { out = Parser(detail::read_whole_file(path, std::size_t{1} << 30), path).run(); });
}

Status format_bvh(const Skeleton& skeleton, const ChannelCurves& curves, std::string& text) {
  const int n = skeleton.size();
  if (static_cast<int>(curves.layout.size()) != n ||
      static_cast<int>(curves.first_channel.size()) != n ||
      curves.values.size() != static_cast<size_t>(curves.frame_count) * curves.channel_count)
    return {StatusCode::kInvalidArgument, "format_bvh: the channel curves do not match the skeleton (" +
                                              std::to_string(curves.layout.size()) + " joints' channels, " +
                                              std::to_string(n) + " joints)"};
  if (Status st = validate(skeleton); !st) return {StatusCode::kInvalidArgument, "format_bvh: " + st.message()};
  std::vector<std::vector<int>> children(static_cast<size_t>(n));
  for (int j = 0; j < n; ++j)
    if (skeleton.joints[j].parent >= 0) children[skeleton.joints[j].parent].push_back(j);
  std::string out = "HIERARCHY\n";
  std::vector<int> order;  // joints in the order the file lists them (depth first)
  for (int j = 0; j < n; ++j)
    if (skeleton.joints[j].parent < 0) write_joint(out, skeleton, curves, children, j, 0, order);
  out += "MOTION\nFrames: " + std::to_string(curves.frame_count) + "\nFrame Time: ";
  append_number(out, curves.frame_time);
  out += '\n';
  out.reserve(out.size() + curves.values.size() * 10);
  for (int f = 0; f < curves.frame_count; ++f) {
    bool first = true;
    for (int j : order) {
      for (int k = 0; k < curves.layout[j].count; ++k) {
        if (!first) out += ' ';
        first = false;
        append_number(out, curves.value(f, curves.first_channel[j] + k));
      }
    }
    out += '\n';
  }
  text = std::move(out);
  return {};
}

Status write_bvh(const std::string& path, const Skeleton& skeleton, const ChannelCurves& curves) {
  std::string text;
  if (Status st = format_bvh(skeleton, curves, text); !st) return st;
  return write_file_atomic(path, text);
}

}  // namespace toonamp::io
