#pragma once
// A small JSON reader/writer that remembers where every value came from, so that scene
// errors can name the line and column. Only toonamp::io and tools use it; the plugin core never
// does. Every failure is a kParse Status reading "file:line:column: what".

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "toonamp/export.h"
#include "toonamp/status.h"

namespace toonamp TOONAMP_VISIBLE {
namespace io {

class Json {
 public:
  enum class Kind { null, boolean, number, string, array, object };

  Kind kind = Kind::null;
  bool boolean = false;
  double number = 0.0;
  bool single = false;  // written as the shortest text of a float (exact float round trip)
  std::string string;
  std::vector<Json> items;                            // array
  std::vector<std::pair<std::string, Json>> members;  // object, in file order
  std::uint32_t line = 0, column = 0;                 // where the value starts (1-based)
  std::uint32_t key_line = 0, key_column = 0;         // where its field name starts, in an object

  static Json make_number(double v);
  static Json make_float(float v);
  static Json make_string(std::string v);
  static Json make_bool(bool v);
  static Json make_array(std::vector<Json> v = {});
  static Json make_object();
  Json& add(std::string key, Json value);  // object member, appended in order

  const Json* find(std::string_view key) const;
  static const char* kind_name(Kind k);
};

struct JsonLimits {
  std::uint32_t max_depth = 64;           // nesting; deeper input is refused, never a stack overflow
  std::size_t max_values = 20'000'000;    // total values in a document
};

// Parses text (UTF-8) into `out`. Fails with kParse ("file:line:column: what") on the first
// problem: syntax, duplicate keys, trailing data, numbers out of range, control characters in
// strings, nesting or size over the limits; `out` is then unchanged. Costs O(size of text).
Status parse_json(std::string_view text, const std::string& file, Json& out, const JsonLimits& limits = {});

// Writes JSON with two-space indentation; arrays of numbers stay on one line. Numbers use the
// shortest text that reads back to the same double, so a round trip is exact.
std::string write_json(const Json& value);

std::string number_text(double v);  // shortest round-trip text of a double

// Helpers for readers built on Json. Each checks one value and, when it is not what is asked,
// returns a kParse Status naming the file, line and column ("file:3:14: exaggerate is 400 but
// must be between -90 and 90"), leaving `out` unchanged; each is O(1) but read_array's and
// JsonObjectReader's checks, O(items). `what` names the value in the message.

// A kParse Status at the value's line and column: "file:line:column: message".
Status error_at(const std::string& file, const Json& at, const std::string& message);

// Reads the members of one object and reports any it did not ask for.
class JsonObjectReader {
 public:
  // Takes the file's name (kept by reference: it must outlive the reader), a value that should
  // be an object and what it is ("the clip file").
  JsonObjectReader(const std::string& file, const Json& object, std::string what);
  // ok, or the kParse Status that the value is not an object (every call below then fails or
  // finds nothing).
  Status check() const;
  const Json* optional(std::string_view key);  // nullptr when absent
  // Writes the member to `out`; fails when it is absent: "<what> is missing the field 'key'".
  Status required(std::string_view key, const Json*& out);
  // Fails on the first member that was never asked for: "unknown field 'x' in <what> (known
  // fields: ...)", at the field's name.
  Status finish() const;

  const std::string& file() const { return file_; }
  const Json& object() const { return object_; }

 private:
  const std::string& file_;
  const Json& object_;
  std::string what_;
  std::vector<std::string_view> asked_;
};

// A number in [lo, hi].
Status read_number(const std::string& file, const Json& v, std::string_view what, double lo, double hi, double& out);
// A whole number in [lo, hi].
Status read_integer(const std::string& file, const Json& v, std::string_view what, std::int64_t lo, std::int64_t hi,
                    std::int64_t& out);
Status read_bool(const std::string& file, const Json& v, std::string_view what, bool& out);
Status read_string(const std::string& file, const Json& v, std::string_view what, std::string& out);
// An array with between lo and hi items; `out` points at its items (inside `v`).
Status read_array(const std::string& file, const Json& v, std::string_view what, std::size_t lo, std::size_t hi,
                  const std::vector<Json>*& out);

}  // namespace io
}  // namespace toonamp
