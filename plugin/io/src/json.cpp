#include "toonamp/io/json.h"

#include <charconv>
#include <cmath>
#include <cstring>

#include "json_read.h"

namespace toonamp::io {

using detail::ParseError;

Json Json::make_number(double v) {
  Json j;
  j.kind = Kind::number;
  j.number = v;
  return j;
}
Json Json::make_float(float v) {
  Json j = make_number(v);
  j.single = true;
  return j;
}
Json Json::make_string(std::string v) {
  Json j;
  j.kind = Kind::string;
  j.string = std::move(v);
  return j;
}
Json Json::make_bool(bool v) {
  Json j;
  j.kind = Kind::boolean;
  j.boolean = v;
  return j;
}
Json Json::make_array(std::vector<Json> v) {
  Json j;
  j.kind = Kind::array;
  j.items = std::move(v);
  return j;
}
Json Json::make_object() {
  Json j;
  j.kind = Kind::object;
  return j;
}
Json& Json::add(std::string key, Json value) {
  members.emplace_back(std::move(key), std::move(value));
  return members.back().second;
}
const Json* Json::find(std::string_view key) const {
  for (const auto& [k, v] : members)
    if (k == key) return &v;
  return nullptr;
}
const char* Json::kind_name(Kind k) {
  switch (k) {
    case Kind::null: return "null";
    case Kind::boolean: return "a boolean";
    case Kind::number: return "a number";
    case Kind::string: return "a string";
    case Kind::array: return "an array";
    case Kind::object: return "an object";
  }
  return "?";
}

namespace {

class Parser {
 public:
  Parser(std::string_view text, const std::string& file, const JsonLimits& limits)
      : text_(text), file_(file), limits_(limits) {}

  Json document() {
    // A UTF-8 byte-order mark is harmless; skip it.
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") advance(3);
    skip_space();
    if (at_end()) error("the file is empty; expected a JSON object");
    Json v = value(0);
    skip_space();
    if (!at_end()) error(std::string("unexpected '") + peek() + "' after the end of the document");
    return v;
  }

 private:
  std::string_view text_;
  const std::string& file_;
  const JsonLimits& limits_;
  std::size_t pos_ = 0;
  std::uint32_t line_ = 1, column_ = 1;
  std::size_t values_ = 0;

  bool at_end() const { return pos_ >= text_.size(); }
  char peek() const { return at_end() ? '\0' : text_[pos_]; }
  void advance(std::size_t n = 1) {
    for (std::size_t i = 0; i < n && pos_ < text_.size(); ++i, ++pos_) {
      if (text_[pos_] == '\n') {
        ++line_;
        column_ = 1;
      } else if ((static_cast<unsigned char>(text_[pos_]) & 0xC0) != 0x80) {
        ++column_;  // count characters, not UTF-8 continuation bytes
      }
    }
  }
  [[noreturn]] void error(const std::string& message) const {
    throw ParseError(file_, line_, column_, message);
  }
  [[noreturn]] void error_at(std::uint32_t line, std::uint32_t column, const std::string& m) const {
    throw ParseError(file_, line, column, m);
  }
  std::string describe_here() const {
    if (at_end()) return "the end of the file";
    const char c = peek();
    if (static_cast<unsigned char>(c) < 0x20) return "a control character";
    return std::string("'") + c + "'";
  }

  void skip_space() {
    for (;;) {
      const char c = peek();
      if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
        advance();
      } else {
        return;
      }
    }
  }

  Json value(std::uint32_t depth) {
    if (depth > limits_.max_depth)
      error("nesting is deeper than " + std::to_string(limits_.max_depth) + " levels");
    if (++values_ > limits_.max_values) error("too many values in one document");
    Json v;
    v.line = line_;
    v.column = column_;
    const char c = peek();
    if (c == '{') {
      v.kind = Json::Kind::object;
      object(v, depth);
    } else if (c == '[') {
      v.kind = Json::Kind::array;
      array(v, depth);
    } else if (c == '"') {
      v.kind = Json::Kind::string;
      v.string = string_literal();
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.kind = Json::Kind::number;
      v.number = number();
    } else if (literal("true")) {
      v.kind = Json::Kind::boolean;
      v.boolean = true;
    } else if (literal("false")) {
      v.kind = Json::Kind::boolean;
    } else if (literal("null")) {
      v.kind = Json::Kind::null;
    } else {
      error("expected a value (object, array, string, number, true, false or null) but found " +
            describe_here());
    }
    return v;
  }

  bool literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    advance(word.size());
    return true;
  }

  void object(Json& v, std::uint32_t depth) {
    advance();  // {
    skip_space();
    if (peek() == '}') {
      advance();
      return;
    }
    for (;;) {
      skip_space();
      if (peek() != '"') error("expected a field name in double quotes but found " + describe_here());
      const std::uint32_t key_line = line_, key_column = column_;
      std::string key = string_literal();
      for (const auto& m : v.members)
        if (m.first == key) error_at(key_line, key_column, "duplicate field '" + key + "'");
      skip_space();
      if (peek() != ':') error("expected ':' after field '" + key + "' but found " + describe_here());
      advance();
      skip_space();
      Json child = value(depth + 1);
      child.key_line = key_line;
      child.key_column = key_column;
      v.members.emplace_back(std::move(key), std::move(child));
      skip_space();
      if (peek() == ',') {
        advance();
        skip_space();
        if (peek() == '}') error("trailing comma before '}'");
        continue;
      }
      if (peek() == '}') {
        advance();
        return;
      }
      error("expected ',' or '}' in object but found " + describe_here());
    }
  }

  void array(Json& v, std::uint32_t depth) {
    advance();  // [
    skip_space();
    if (peek() == ']') {
      advance();
      return;
    }
    for (;;) {
      skip_space();
      v.items.push_back(value(depth + 1));
      skip_space();
      if (peek() == ',') {
        advance();
        skip_space();
        if (peek() == ']') error("trailing comma before ']'");
        continue;
      }
      if (peek() == ']') {
        advance();
        return;
      }
      error("expected ',' or ']' in array but found " + describe_here());
    }
  }

  double number() {
    const std::size_t start = pos_;
    const std::uint32_t line = line_, column = column_;
    std::size_t end = pos_;
    if (text_[end] == '-') ++end;
    auto digits = [&] {
      const std::size_t s = end;
      while (end < text_.size() && text_[end] >= '0' && text_[end] <= '9') ++end;
      return end - s;
    };
    const std::size_t int_start = end;
    if (digits() == 0) error_at(line, column, "a number needs digits");
    if (text_[int_start] == '0' && end - int_start > 1)
      error_at(line, column, "numbers cannot have leading zeros");
    if (end < text_.size() && text_[end] == '.') {
      ++end;
      if (digits() == 0) error_at(line, column, "expected digits after the decimal point");
    }
    if (end < text_.size() && (text_[end] == 'e' || text_[end] == 'E')) {
      ++end;
      if (end < text_.size() && (text_[end] == '+' || text_[end] == '-')) ++end;
      if (digits() == 0) error_at(line, column, "expected digits in the exponent");
    }
    double out = 0.0;
    const auto r = std::from_chars(text_.data() + start, text_.data() + end, out);
    if (r.ec == std::errc::result_out_of_range || !std::isfinite(out))
      error_at(line, column, "number out of range: " + std::string(text_.substr(start, end - start)));
    if (r.ec != std::errc()) error_at(line, column, "malformed number");
    advance(end - start);
    return out;
  }

  void append_utf8(std::string& s, std::uint32_t cp) {
    if (cp < 0x80) {
      s += static_cast<char>(cp);
    } else if (cp < 0x800) {
      s += static_cast<char>(0xC0 | (cp >> 6));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      s += static_cast<char>(0xE0 | (cp >> 12));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      s += static_cast<char>(0xF0 | (cp >> 18));
      s += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      s += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      s += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  std::uint32_t hex4() {
    std::uint32_t cp = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = peek();
      std::uint32_t d;
      if (c >= '0' && c <= '9') d = static_cast<std::uint32_t>(c - '0');
      else if (c >= 'a' && c <= 'f') d = static_cast<std::uint32_t>(c - 'a' + 10);
      else if (c >= 'A' && c <= 'F') d = static_cast<std::uint32_t>(c - 'A' + 10);
      else error("expected four hex digits after \\u");
      cp = cp * 16 + d;
      advance();
    }
    return cp;
  }

  std::string string_literal() {
    const std::uint32_t line = line_, column = column_;
    advance();  // opening quote
    std::string s;
    for (;;) {
      if (at_end()) error_at(line, column, "string is not closed (missing '\"')");
      const char c = peek();
      if (c == '"') {
        advance();
        return s;
      }
      if (static_cast<unsigned char>(c) < 0x20)
        error("control character inside a string (a newline needs \\n)");
      if (c != '\\') {
        s += c;
        advance();
        continue;
      }
      advance();
      const char e = peek();
      switch (e) {
        case '"': s += '"'; break;
        case '\\': s += '\\'; break;
        case '/': s += '/'; break;
        case 'b': s += '\b'; break;
        case 'f': s += '\f'; break;
        case 'n': s += '\n'; break;
        case 'r': s += '\r'; break;
        case 't': s += '\t'; break;
        case 'u': {
          advance();
          std::uint32_t cp = hex4();
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (!literal("\\u")) error("unpaired UTF-16 surrogate in \\u escape");
            const std::uint32_t lo = hex4();
            if (lo < 0xDC00 || lo > 0xDFFF) error("invalid UTF-16 surrogate pair");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            error("unpaired UTF-16 surrogate in \\u escape");
          }
          append_utf8(s, cp);
          continue;
        }
        default: error(std::string("unknown escape '\\") + e + "' in string");
      }
      advance();
    }
  }
};

void write_string(std::string& out, const std::string& s) {
  out += '"';
  for (const char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
}

void write_number(std::string& out, double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

bool is_flat(const Json& v) {
  for (const Json& i : v.items)
    if (i.kind == Json::Kind::array || i.kind == Json::Kind::object) return false;
  return true;
}

void write_value(std::string& out, const Json& v, int indent) {
  const std::string pad(static_cast<std::size_t>(indent) * 2, ' ');
  switch (v.kind) {
    case Json::Kind::null: out += "null"; break;
    case Json::Kind::boolean: out += v.boolean ? "true" : "false"; break;
    case Json::Kind::number:
      if (v.single) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, static_cast<float>(v.number));
        out.append(buf, r.ptr);
      } else {
        write_number(out, v.number);
      }
      break;
    case Json::Kind::string: write_string(out, v.string); break;
    case Json::Kind::array: {
      if (v.items.empty()) {
        out += "[]";
        break;
      }
      // Short rows of scalars (points, colours) read best on one line.
      if (is_flat(v)) {
        out += '[';
        for (std::size_t i = 0; i < v.items.size(); ++i) {
          if (i) out += ", ";
          write_value(out, v.items[i], indent);
        }
        out += ']';
        break;
      }
      out += "[\n";
      for (std::size_t i = 0; i < v.items.size(); ++i) {
        out += pad + "  ";
        write_value(out, v.items[i], indent + 1);
        out += i + 1 < v.items.size() ? ",\n" : "\n";
      }
      out += pad + "]";
      break;
    }
    case Json::Kind::object: {
      if (v.members.empty()) {
        out += "{}";
        break;
      }
      out += "{\n";
      for (std::size_t i = 0; i < v.members.size(); ++i) {
        out += pad + "  ";
        write_string(out, v.members[i].first);
        out += ": ";
        write_value(out, v.members[i].second, indent + 1);
        out += i + 1 < v.members.size() ? ",\n" : "\n";
      }
      out += pad + "}";
      break;
    }
  }
}

}  // namespace

Status parse_json(std::string_view text, const std::string& file, Json& out, const JsonLimits& limits) {
  return detail::guarded([&] { out = Parser(text, file, limits).document(); });
}

std::string write_json(const Json& value) {
  std::string out;
  write_value(out, value, 0);
  out += '\n';
  return out;
}

std::string number_text(double v) {
  std::string out;
  write_number(out, v);
  return out;
}

Status error_at(const std::string& file, const Json& at, const std::string& message) {
  return {StatusCode::kParse, detail::locate(file, at.line, at.column, message)};
}

JsonObjectReader::JsonObjectReader(const std::string& file, const Json& object, std::string what)
    : file_(file), object_(object), what_(std::move(what)) {}

Status JsonObjectReader::check() const {
  if (object_.kind == Json::Kind::object) return {};
  return error_at(file_, object_, what_ + " must be an object, not " + Json::kind_name(object_.kind));
}

const Json* JsonObjectReader::optional(std::string_view key) {
  asked_.push_back(key);
  return object_.kind == Json::Kind::object ? object_.find(key) : nullptr;
}

Status JsonObjectReader::required(std::string_view key, const Json*& out) {
  if (Status st = check(); !st) return st;
  const Json* v = optional(key);
  if (!v) return error_at(file_, object_, what_ + " is missing the field '" + std::string(key) + "'");
  out = v;
  return {};
}

Status JsonObjectReader::finish() const {
  if (Status st = check(); !st) return st;
  for (const auto& [key, value] : object_.members) {
    bool known = false;
    for (const auto a : asked_) known = known || a == key;
    if (known) continue;
    std::string expected;
    for (std::size_t i = 0; i < asked_.size(); ++i)
      expected += (i ? ", " : "") + std::string(asked_[i]);
    return {StatusCode::kParse, detail::locate(file_, value.key_line, value.key_column,
                                               "unknown field '" + key + "' in " + what_ + " (known fields: " + expected + ")")};
  }
  return {};
}

Status read_number(const std::string& file, const Json& v, std::string_view what, double lo, double hi, double& out) {
  if (v.kind != Json::Kind::number)
    return error_at(file, v, std::string(what) + " must be a number, not " + Json::kind_name(v.kind));
  if (!(v.number >= lo && v.number <= hi))
    return error_at(file, v,
                    std::string(what) + " is " + number_text(v.number) + " but must be between " + number_text(lo) +
                        " and " + number_text(hi));
  out = v.number;
  return {};
}

Status read_integer(const std::string& file, const Json& v, std::string_view what, std::int64_t lo, std::int64_t hi,
                    std::int64_t& out) {
  if (v.kind != Json::Kind::number || v.number != std::floor(v.number))
    return error_at(file, v, std::string(what) + " must be a whole number");
  if (!(v.number >= static_cast<double>(lo) && v.number <= static_cast<double>(hi)))
    return error_at(file, v,
                    std::string(what) + " is " + number_text(v.number) + " but must be between " + std::to_string(lo) +
                        " and " + std::to_string(hi));
  out = static_cast<std::int64_t>(v.number);
  return {};
}

Status read_bool(const std::string& file, const Json& v, std::string_view what, bool& out) {
  if (v.kind != Json::Kind::boolean)
    return error_at(file, v, std::string(what) + " must be true or false, not " + Json::kind_name(v.kind));
  out = v.boolean;
  return {};
}

Status read_string(const std::string& file, const Json& v, std::string_view what, std::string& out) {
  if (v.kind != Json::Kind::string)
    return error_at(file, v, std::string(what) + " must be a string, not " + Json::kind_name(v.kind));
  out = v.string;
  return {};
}

Status read_array(const std::string& file, const Json& v, std::string_view what, std::size_t lo, std::size_t hi,
                  const std::vector<Json>*& out) {
  if (v.kind != Json::Kind::array)
    return error_at(file, v, std::string(what) + " must be an array, not " + Json::kind_name(v.kind));
  if (v.items.size() < lo || v.items.size() > hi)
    return error_at(file, v,
                    std::string(what) + " has " + std::to_string(v.items.size()) + " items; it must have " +
                        (lo == hi ? std::to_string(lo) : "between " + std::to_string(lo) + " and " + std::to_string(hi)));
  out = &v.items;
  return {};
}

namespace detail {

Json parse_json(std::string_view text, const std::string& file, const JsonLimits& limits) {
  return Parser(text, file, limits).document();
}

void fail_at(const std::string& file, const Json& at, const std::string& message) {
  throw ParseError(file, at.line, at.column, message);
}

ObjectFields::ObjectFields(const std::string& file, const Json& object, std::string what)
    : reader_(file, object, std::move(what)) {
  rethrow(reader_.check());
}

const Json& ObjectFields::required(std::string_view key) {
  const Json* v = nullptr;
  rethrow(reader_.required(key, v));
  return *v;
}

double read_number(const std::string& file, const Json& v, std::string_view what, double lo, double hi) {
  double out = 0.0;
  rethrow(io::read_number(file, v, what, lo, hi, out));
  return out;
}

std::int64_t read_integer(const std::string& file, const Json& v, std::string_view what, std::int64_t lo,
                          std::int64_t hi) {
  std::int64_t out = 0;
  rethrow(io::read_integer(file, v, what, lo, hi, out));
  return out;
}

bool read_bool(const std::string& file, const Json& v, std::string_view what) {
  bool out = false;
  rethrow(io::read_bool(file, v, what, out));
  return out;
}

const std::string& read_string(const std::string& file, const Json& v, std::string_view what) {
  if (v.kind != Json::Kind::string) fail_at(file, v, std::string(what) + " must be a string, not " + Json::kind_name(v.kind));
  return v.string;
}

const std::vector<Json>& read_array(const std::string& file, const Json& v, std::string_view what, std::size_t lo,
                                    std::size_t hi) {
  const std::vector<Json>* out = nullptr;
  rethrow(io::read_array(file, v, what, lo, hi, out));
  return *out;
}

}  // namespace detail

}  // namespace toonamp::io
