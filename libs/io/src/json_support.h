// JSON reading and printing shared by the readers and writers of the patch file and the blocks
// file: typed accessors that name the JSON pointer of a value in every error, and the printer
// that puts objects one member per line and arrays of scalars on one line.
#pragma once

#include "surfgrid/core/error.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace sg::io::json_support {

using Json = nlohmann::ordered_json;

class JsonReader {
public:
  explicit JsonReader(const std::string& file) : file_(file) {}

  [[noreturn]] void fail(const std::string& place, const std::string& reason) const {
    throw_bad_input(file_, place.empty() ? "/" : place, reason);
  }

  static std::string type_name(const Json& j) {
    if (j.is_number_integer()) return "an integer";
    if (j.is_number_float()) return "a number";
    if (j.is_null()) return "null";
    if (j.is_boolean()) return "a boolean";
    if (j.is_string()) return "a string";
    if (j.is_array()) return "an array";
    return "an object";
  }

  void expect_object(const Json& j, const std::string& place) const {
    if (!j.is_object()) fail(place, "expected an object, found " + type_name(j));
  }

  const Json& member(const Json& obj, const char* key, const std::string& place) const {
    expect_object(obj, place);
    auto it = obj.find(key);
    if (it == obj.end()) fail(place, std::string("missing member \"") + key + "\"");
    return *it;
  }
  const Json* optional_member(const Json& obj, const char* key, const std::string& place) const {
    expect_object(obj, place);
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  double number(const Json& j, const std::string& place) const {
    if (j.is_null())
      fail(place, "null where a number is expected (NaN and Inf are not allowed; a JSON writer "
                  "prints them as null)");
    if (!j.is_number()) fail(place, "expected a number, found " + type_name(j));
    const double d = j.get<double>();
    if (!std::isfinite(d)) fail(place, "number is not finite");
    return d;
  }
  int integer(const Json& j, const std::string& place) const {
    if (!j.is_number_integer()) fail(place, "expected an integer, found " + type_name(j));
    if (j.is_number_unsigned()) {
      const auto v = j.get<std::uint64_t>();
      if (v > std::uint64_t(std::numeric_limits<int>::max())) fail(place, "integer too large");
      return int(v);
    }
    const auto v = j.get<std::int64_t>();
    if (v > std::numeric_limits<int>::max() || v < std::numeric_limits<int>::min())
      fail(place, "integer out of range");
    return int(v);
  }
  bool boolean(const Json& j, const std::string& place) const {
    if (!j.is_boolean()) fail(place, "expected true or false, found " + type_name(j));
    return j.get<bool>();
  }
  std::string string(const Json& j, const std::string& place) const {
    if (!j.is_string()) fail(place, "expected a string, found " + type_name(j));
    return j.get<std::string>();
  }
  const Json& array(const Json& j, const std::string& place) const {
    if (!j.is_array()) fail(place, "expected an array, found " + type_name(j));
    return j;
  }

  double number_at(const Json& obj, const char* key, const std::string& place) const {
    return number(member(obj, key, place), place + "/" + key);
  }
  int integer_at(const Json& obj, const char* key, const std::string& place) const {
    return integer(member(obj, key, place), place + "/" + key);
  }
  bool boolean_at(const Json& obj, const char* key, const std::string& place,
                  std::optional<bool> fallback = std::nullopt) const {
    const Json* j = optional_member(obj, key, place);
    if (!j) {
      if (fallback) return *fallback;
      fail(place, std::string("missing member \"") + key + "\"");
    }
    return boolean(*j, place + "/" + key);
  }
  std::string string_at(const Json& obj, const char* key, const std::string& place,
                        std::optional<std::string> fallback = std::nullopt) const {
    const Json* j = optional_member(obj, key, place);
    if (!j) {
      if (fallback) return *fallback;
      fail(place, std::string("missing member \"") + key + "\"");
    }
    return string(*j, place + "/" + key);
  }

  /// An array of numbers; expected_count < 0 accepts any length.
  std::vector<double> numbers(const Json& j, const std::string& place, long long expected_count,
                              const std::string& count_rule) const {
    array(j, place);
    if (expected_count >= 0 && (long long)j.size() != expected_count)
      fail(place, std::to_string(j.size()) + " numbers, expected " +
                      std::to_string(expected_count) + " (" + count_rule + ")");
    std::vector<double> out(j.size());
    for (size_t k = 0; k < j.size(); ++k) out[k] = number(j[k], place + "/" + std::to_string(k));
    return out;
  }

protected:
  const std::string& file_;
};

// "line L, column C" of a byte offset, for JSON syntax errors.
inline std::string line_column(const std::string& text, size_t byte) {
  size_t line = 1, column = 1;
  for (size_t k = 0; k < byte && k < text.size(); ++k) {
    if (text[k] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's message without its "[json.exception.parse_error.101] parse error at ...: " prefix.
inline std::string short_json_message(const std::string& what) {
  const size_t column = what.find("column ");
  if (column != std::string::npos) {
    const size_t colon = what.find(": ", column);
    if (colon != std::string::npos) return what.substr(colon + 2);
  }
  const size_t bracket = what.find("] ");
  return bracket == std::string::npos ? what : what.substr(bracket + 2);
}

// The JSON document of a file's text; a syntax error or a number too large for a double (it would
// be Inf) is sg::Error(BadInput) naming the file and the line and column.
inline Json parse_document(const std::string& text, const std::string& path) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    const bool truncated = e.byte >= text.size();
    throw_bad_input(path, line_column(text, e.byte == 0 ? 0 : e.byte - 1),
                    (truncated ? "truncated (unexpected end of input): " : "not valid JSON: ") +
                        short_json_message(e.what()));
  } catch (const Json::exception& e) {
    throw_bad_input(path, "", "not valid JSON: " + short_json_message(e.what()));
  }
}

inline std::string dump_one_line(const Json& j) {
  // Names from CAD files may not be valid UTF-8: replace bad bytes rather than fail.
  return j.dump(-1, ' ', false, Json::error_handler_t::replace);
}

inline bool is_flat(const Json& j) {
  for (const Json& e : j)
    if (e.is_structured()) return false;
  return true;
}

// Objects one member per line, arrays of scalars on one line: readable and diff-friendly.
inline void print(const Json& j, std::string& out, int indent) {
  const std::string pad(size_t(indent + 2), ' ');
  if (j.is_object() && !j.empty()) {
    out += "{\n";
    size_t k = 0;
    for (auto it = j.begin(); it != j.end(); ++it, ++k) {
      out += pad;
      out += dump_one_line(Json(it.key()));
      out += ": ";
      print(it.value(), out, indent + 2);
      out += k + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(size_t(indent), ' ') + "}";
  } else if (j.is_array() && !j.empty() && !is_flat(j)) {
    out += "[\n";
    for (size_t k = 0; k < j.size(); ++k) {
      out += pad;
      print(j[k], out, indent + 2);
      out += k + 1 < j.size() ? ",\n" : "\n";
    }
    out += std::string(size_t(indent), ' ') + "]";
  } else {
    out += dump_one_line(j);
  }
}

} // namespace sg::io::json_support
