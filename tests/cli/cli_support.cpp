#include "cli_support.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace sg::test::cli {

std::set<std::string> list_dir(const std::string& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec))
    names.insert(entry.path().filename().string());
  return names;
}

std::string q(const std::string& s) {
  std::string r = "'";
  for (char c : s) {
    if (c == '\'')
      r += "'\\''";
    else
      r += c;
  }
  return r + "'";
}

namespace {

void make(const std::string& command) {
  ToolRun run = run_command(command);
  if (run.exit_code != 0)
    throw std::runtime_error("making test inputs failed: " + command + ": " + run.err);
}

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::istringstream in(text);
  std::string out, l;
  for (int n = 0; std::getline(in, l); ++n) out += (n == line ? with : l) + "\n";
  return out;
}

} // namespace

const Inputs& inputs() {
  static std::unique_ptr<TempDir> dir;
  static Inputs in;
  if (dir) return in;
  dir = std::make_unique<TempDir>();
  in.dir = dir->path();
  auto f = [&](const std::string& n) { return dir->file(n); };
  in.patches = f("rocket.nurbs.json");
  in.other_patches = f("cc.nurbs.json");
  in.grid = f("rocket1.sgrid");
  in.grid_text = f("rocket1-text.sgrid");
  in.grid_body = f("rocket2.sgrid");
  in.points = f("cloud.xyz");
  in.step = f("rocket.step");
  const std::string sample = q(tool_path("sg-sample")), tfi = q(tool_path("sg-tfi"));
  make(sample + " rocket -o " + q(in.patches));
  make(sample + " concave-convex -o " + q(in.other_patches));
  make(sample + " rocket -o " + q(in.step));
  make(sample + " cloud concave-convex --count 400 -o " + q(in.points));
  make(tfi + " " + q(in.patches) + " --patch 1 --size 21x11 -o " + q(in.grid));
  make(tfi + " " + q(in.patches) + " --patch 1 --size 21x11 --text -o " + q(in.grid_text));
  make(tfi + " " + q(in.patches) + " --patch 2 --size 21x11 -o " + q(in.grid_body));

  auto half = [&](const std::string& from, const std::string& name) {
    const std::string bytes = read_file(from);
    write_file(f(name), bytes.substr(0, bytes.size() / 2));
    return f(name);
  };
  in.truncated_patches = half(in.patches, "truncated.nurbs.json");
  in.truncated_grid = half(in.grid, "truncated.sgrid");
  in.truncated_grid_text = half(in.grid_text, "truncated-text.sgrid");
  in.truncated_step = half(in.step, "truncated.step");

  // Text grid: line 0 is the header, then u values; make node (5,0)'s x NaN.
  in.nan_grid_text = f("nan-text.sgrid");
  write_file(in.nan_grid_text, replace_line(read_file(in.grid_text), 1 + 2 * 21 * 11 + 5, "nan"));
  // Patch file with a pole coordinate that overflows to infinity (JSON has no NaN).
  in.inf_patches = f("inf.nurbs.json");
  {
    std::string text = read_file(in.patches);
    const size_t poles = text.find("\"poles\"");
    const size_t digit = text.find_first_of("-0123456789", poles);
    const size_t end = text.find_first_not_of("-+.eE0123456789", digit);
    write_file(in.inf_patches, text.substr(0, digit) + "1e999" + text.substr(end));
  }
  in.nan_points = f("nan.xyz");
  write_file(in.nan_points, replace_line(read_file(in.points), 7, "1.0 nan 2.0"));
  in.short_line_points = f("short.xyz");
  write_file(in.short_line_points, replace_line(read_file(in.points), 9, "1.0 2.0"));
  in.empty = f("empty.sgrid");
  write_file(in.empty, "");
  in.directory = f("a-directory.sgrid");
  std::filesystem::create_directory(in.directory);
  in.missing = f("no-such-file.nurbs.json");
  return in;
}

std::string expect_refusal(const std::string& tool, const std::string& args, std::set<int> codes,
                           const std::string& mention, const std::string& prefix) {
  TempDir out_dir;
  std::string expanded = args;
  for (size_t at; (at = expanded.find("OUT")) != std::string::npos;)
    expanded.replace(at, 3, q(out_dir.file("out")));
  const std::string command = prefix + q(tool_path(tool)) + " " + expanded;
  ToolRun run = run_command(command);
  INFO("command: " << command);
  INFO("exit " << run.exit_code << ", stderr: [" << run.err << "]");
  CHECK(codes.count(run.exit_code) == 1);
  const size_t newline = run.err.find('\n');
  CHECK(newline != std::string::npos);
  CHECK(newline == run.err.size() - 1); // exactly one line
  CHECK(run.err.rfind(tool + ": ", 0) == 0);
  CHECK(run.err.find(mention) != std::string::npos);
  CHECK(list_dir(out_dir.path()).empty()); // no output file, no temporary file
  return run.err;
}

} // namespace sg::test::cli
