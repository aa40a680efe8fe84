#pragma once
// The JSON helpers of toonamp/io/json.h as the readers inside toonamp::io use them: each returns
// the value and throws its failure (failure.h) instead of returning a Status, so a reader deep in
// a scene or glTF file reads straight on; the public functions catch it at their boundary.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "failure.h"
#include "toonamp/io/json.h"

namespace toonamp::io::detail {

// parse_json, returning the document.
Json parse_json(std::string_view text, const std::string& file, const JsonLimits& limits = {});

[[noreturn]] void fail_at(const std::string& file, const Json& at, const std::string& message);

// JsonObjectReader: the constructor throws when the value is not an object, required() returns
// the member and finish() throws on one never asked for.
class ObjectFields {
 public:
  ObjectFields(const std::string& file, const Json& object, std::string what);
  const Json* optional(std::string_view key) { return reader_.optional(key); }
  const Json& required(std::string_view key);
  void finish() const { rethrow(reader_.finish()); }
  const std::string& file() const { return reader_.file(); }
  const Json& object() const { return reader_.object(); }

 private:
  JsonObjectReader reader_;
};

double read_number(const std::string& file, const Json& v, std::string_view what, double lo, double hi);
std::int64_t read_integer(const std::string& file, const Json& v, std::string_view what, std::int64_t lo,
                          std::int64_t hi);
bool read_bool(const std::string& file, const Json& v, std::string_view what);
const std::string& read_string(const std::string& file, const Json& v, std::string_view what);
const std::vector<Json>& read_array(const std::string& file, const Json& v, std::string_view what, std::size_t lo,
                                    std::size_t hi);

}  // namespace toonamp::io::detail
