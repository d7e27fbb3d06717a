#include "surfgrid/cad/face_selection.h"

#include "surfgrid/core/error.h"

#include <algorithm>
#include <cctype>
#include <climits>

namespace sg::cad {
namespace {

[[noreturn]] void bad(const std::string& text, const std::string& why) {
  throw_usage("--faces '" + text + "': " + why + " (expected ids and ranges like 1,4-7)");
}

int parse_id(const std::string& text, const std::string& item) {
  if (item.empty() || item.size() > 9) bad(text, "'" + item + "' is not a face id");
  for (char c : item)
    if (!std::isdigit(static_cast<unsigned char>(c))) bad(text, "'" + item + "' is not a face id");
  const int id = std::stoi(item);
  if (id < 1) bad(text, "face ids start at 1");
  return id;
}

std::string trim(const std::string& s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

} // namespace

std::vector<int> parse_face_selection(const std::string& text) {
  std::vector<int> ids;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    const std::string item =
        trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (item.empty()) bad(text, "empty item");
    const size_t dash = item.find('-');
    if (dash == std::string::npos) {
      ids.push_back(parse_id(text, item));
    } else {
      const int a = parse_id(text, trim(item.substr(0, dash)));
      const int b = parse_id(text, trim(item.substr(dash + 1)));
      if (a > b) bad(text, "range " + item + " runs backwards");
      if (b - a > 10000000) bad(text, "range " + item + " is too long");
      for (int id = a; id <= b; ++id) ids.push_back(id);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::vector<int> checked_face_ids(const std::string& path, const std::vector<int>& requested,
                                  int face_count) {
  std::vector<int> ids = requested;
  if (ids.empty())
    for (int i = 1; i <= face_count; ++i) ids.push_back(i);
  for (int id : ids)
    if (id < 1 || id > face_count)
      throw_bad_input(path, "",
                      "face " + std::to_string(id) + " does not exist (the model has " +
                          std::to_string(face_count) + " faces)");
  return ids;
}

} // namespace sg::cad
