// Private helpers of the exporters: binary values in a chosen byte order, base64, shortest
// round-trip decimal text. Not installed; used by export_*.cpp and plot3d.cpp only.
#pragma once

#include "surfgrid/io/export_block.h"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace sg::io::detail {

/// Append the bytes of `value` to `out`, in byte order `order`.
template <typename T> void append_binary(std::vector<char>& out, T value, ByteOrder order) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if (order != native_byte_order())
    for (size_t a = 0, b = sizeof(T) - 1; a < b; ++a, --b) std::swap(bytes[a], bytes[b]);
  out.insert(out.end(), bytes, bytes + sizeof(T));
}

/// Read a T stored in byte order `order` at `data`.
template <typename T> T load_binary(const char* data, ByteOrder order) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, data, sizeof(T));
  if (order != native_byte_order())
    for (size_t a = 0, b = sizeof(T) - 1; a < b; ++a, --b) std::swap(bytes[a], bytes[b]);
  T value;
  std::memcpy(&value, bytes, sizeof(T));
  return value;
}

/// Append the reals in the output precision.
inline void append_reals(std::vector<char>& out, const std::vector<double>& values,
                         Precision precision, ByteOrder order) {
  for (double v : values) {
    if (precision == Precision::double_precision)
      append_binary<double>(out, v, order);
    else
      append_binary<float>(out, static_cast<float>(v), order);
  }
}

/// The shortest decimal text that reads back to the same value in the output precision.
inline std::string real_text(double value, Precision precision) {
  char buffer[64];
  std::to_chars_result r =
      precision == Precision::double_precision
          ? std::to_chars(buffer, buffer + sizeof buffer, value)
          : std::to_chars(buffer, buffer + sizeof buffer, static_cast<float>(value));
  return std::string(buffer, r.ptr);
}

/// RFC 4648 base64 with padding.
inline std::string base64(const std::vector<char>& bytes) {
  static const char table[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    uint32_t n = (uint32_t(uint8_t(bytes[i])) << 16) | (uint32_t(uint8_t(bytes[i + 1])) << 8) |
                 uint32_t(uint8_t(bytes[i + 2]));
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += table[(n >> 6) & 63];
    out += table[n & 63];
  }
  if (i + 1 == bytes.size()) {
    uint32_t n = uint32_t(uint8_t(bytes[i])) << 16;
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    uint32_t n = (uint32_t(uint8_t(bytes[i])) << 16) | (uint32_t(uint8_t(bytes[i + 1])) << 8);
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += table[(n >> 6) & 63];
    out += '=';
  }
  return out;
}

} // namespace sg::io::detail
