#include "surfgrid/cad/repair_iges_columns.h"

#include <cctype>
#include <cstdio>
#include <string_view>
#include <vector>

namespace sg::cad {
namespace {

// Calls fn(record) for each of the file's 80-column records. Lines end in "\n" or "\r\n"; a file
// without any line break is cut into 80-character records. A record may be shorter than 80
// columns: the rest are blanks (column()).
template <class F> void for_each_record(const std::string& text, F fn) {
  const std::string_view all(text);
  if (all.find('\n') == std::string_view::npos && all.size() > 80) {
    for (size_t i = 0; i < all.size(); i += 80) fn(all.substr(i, 80));
    return;
  }
  size_t start = 0;
  while (start < all.size()) {
    size_t end = all.find('\n', start);
    if (end == std::string_view::npos) end = all.size();
    std::string_view line = all.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    fn(line);
    start = end + 1;
  }
}

char column(std::string_view record, size_t i) {
  return i < record.size() ? record[i] : ' ';
}

std::vector<std::string> split_records(const std::string& text) {
  std::vector<std::string> records;
  for_each_record(text, [&](std::string_view r) {
    records.emplace_back(r);
    if (records.back().size() < 80) records.back().resize(80, ' ');
  });
  return records;
}

bool parse_int(const std::string& field, int& value) {
  size_t i = 0;
  while (i < field.size() && field[i] == ' ') ++i;
  if (i == field.size()) return false;
  long v = 0;
  for (; i < field.size(); ++i) {
    if (field[i] == ' ') break;
    if (!std::isdigit(static_cast<unsigned char>(field[i]))) return false;
    v = v * 10 + (field[i] - '0');
    if (v > 99999999) return false;
  }
  value = int(v);
  return true;
}

std::string right(int value, int width) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%*d", width, value);
  return buffer;
}

// The parameter and record delimiters from the Global section (IGES 5.3 §2.2.3, fields 1-2).
void global_delimiters(const std::vector<const std::string*>& global, char& pd, char& rd) {
  std::string g;
  for (const auto* r : global) g += r->substr(0, 72);
  pd = ',';
  rd = ';';
  size_t pos = 0;
  if (g.compare(0, 2, "1H") == 0 && g.size() > 2) {
    pd = g[2];
    pos = 3;
  }
  if (pos < g.size() && g[pos] == pd) ++pos; // the delimiter after field 1
  if (g.compare(pos, 2, "1H") == 0 && g.size() > pos + 2) rd = g[pos + 2];
}

// Split one entity's parameter text into tokens up to the record delimiter. Hollerith strings
// (nH followed by n characters) are kept whole even when they hold delimiters.
bool tokenize(const std::string& text, char pd, char rd, std::vector<std::string>& tokens) {
  size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && text[i] == ' ') ++i;
    std::string token;
    size_t digits_end = i;
    while (digits_end < text.size() && std::isdigit(static_cast<unsigned char>(text[digits_end])))
      ++digits_end;
    if (digits_end > i && digits_end < text.size() && text[digits_end] == 'H') {
      const int n = std::stoi(text.substr(i, digits_end - i));
      if (digits_end + 1 + n > text.size()) return false;
      token = text.substr(i, digits_end + 1 + n - i);
      i = digits_end + 1 + n;
      while (i < text.size() && text[i] == ' ') ++i;
    } else {
      while (i < text.size() && text[i] != pd && text[i] != rd) token += text[i++];
      while (!token.empty() && token.back() == ' ') token.pop_back();
    }
    if (i >= text.size()) return false; // no record delimiter
    tokens.push_back(token);
    if (text[i] == rd) return true;
    ++i; // the parameter delimiter
  }
  return false;
}

} // namespace

bool iges_has_column65_data(const std::string& text) {
  bool found = false; // scanned in place: a copy of every record was 3% of a large import
  for_each_record(text, [&](std::string_view r) {
    found = found || (column(r, 72) == 'P' && column(r, 64) != ' ');
  });
  return found;
}

std::optional<std::string> repair_iges_columns(const std::string& text) {
  const std::vector<std::string> records = split_records(text);
  std::vector<const std::string*> start, global, directory, parameter;
  bool column65 = false;
  for (const auto& r : records) {
    switch (r[72]) {
    case 'S':
      start.push_back(&r);
      break;
    case 'G':
      global.push_back(&r);
      break;
    case 'D':
      directory.push_back(&r);
      break;
    case 'P':
      parameter.push_back(&r);
      column65 = column65 || r[64] != ' ';
      break;
    case 'T':
      break;
    default:
      return std::nullopt; // not a plain fixed-format IGES file
    }
  }
  if (!column65 || directory.empty() || directory.size() % 2 != 0) return std::nullopt;
  char pd = ',', rd = ';';
  global_delimiters(global, pd, rd);

  std::vector<std::string> new_directory;
  std::vector<std::string> new_parameter;
  for (size_t k = 0; k < directory.size(); k += 2) {
    std::string line1 = *directory[k], line2 = *directory[k + 1];
    int pointer = 0, count = 0;
    if (!parse_int(line1.substr(8, 8), pointer) || !parse_int(line2.substr(24, 8), count))
      return std::nullopt;
    if (pointer < 1 || count < 1 || size_t(pointer - 1 + count) > parameter.size())
      return std::nullopt;
    const int de = int(k) + 1;
    std::string joined;
    for (int i = 0; i < count; ++i) {
      const std::string& r = *parameter[size_t(pointer - 1 + i)];
      int back = 0;
      if (!parse_int(r.substr(65, 7), back) || back != de) return std::nullopt;
      joined += r.substr(0, 65);
    }
    std::vector<std::string> tokens;
    if (!tokenize(joined, pd, rd, tokens)) return std::nullopt;

    const int new_pointer = int(new_parameter.size()) + 1;
    std::string line;
    auto flush = [&] {
      line.resize(64, ' ');
      new_parameter.push_back(line + " " + right(de, 7) + "P" +
                              right(int(new_parameter.size()) + 1, 7));
      line.clear();
    };
    for (size_t t = 0; t < tokens.size(); ++t) {
      std::string piece = tokens[t] + (t + 1 == tokens.size() ? rd : pd);
      if (line.size() + piece.size() > 64 && !line.empty()) flush();
      while (piece.size() > 64) { // only a long Hollerith string can be; strings may span records
        line = piece.substr(0, 64);
        piece.erase(0, 64);
        flush();
      }
      line += piece;
    }
    if (!line.empty()) flush();
    const int new_count = int(new_parameter.size()) + 1 - new_pointer;
    line1.replace(8, 8, right(new_pointer, 8));
    line2.replace(24, 8, right(new_count, 8));
    new_directory.push_back(line1);
    new_directory.push_back(line2);
  }

  std::string out;
  out.reserve(text.size() + text.size() / 4);
  for (const auto* r : start) out += *r + "\n";
  for (const auto* r : global) out += *r + "\n";
  for (const auto& r : new_directory) out += r + "\n";
  for (const auto& r : new_parameter) out += r + "\n";
  std::string terminate = "S" + right(int(start.size()), 7) + "G" + right(int(global.size()), 7) +
                          "D" + right(int(new_directory.size()), 7) + "P" +
                          right(int(new_parameter.size()), 7);
  terminate.resize(72, ' ');
  out += terminate + "T      1\n";
  return out;
}

} // namespace sg::cad
