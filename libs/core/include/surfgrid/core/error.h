// sg::Error: the one exception type of surfgrid, and the exit codes of DESIGN.md.
//
// An Error carries a kind (which maps to the process exit code), the file it concerns, the place
// in that file (a line, a JSON pointer, a patch id, a node (i,j), an iteration) and the reason.
// what() is one line: "file: place: reason" (empty parts are left out).
// Libraries throw; only run_tool() (tool_main.h) catches, prints what() and returns exit_code().
#pragma once

#include <stdexcept>
#include <string>

namespace sg {

enum class ErrorKind {
  Usage = 1,      // bad command line
  BadInput = 2,   // bad or unsupported input file
  GateFailed = 3, // a quality gate failed
  Numerical = 4,  // solver diverged, grid folded, fit ill-posed
  Output = 5,     // could not write output
};

/// The process exit code for an error kind (1..5, DESIGN.md "Exit codes").
inline int exit_code(ErrorKind kind) {
  return static_cast<int>(kind);
}

class Error : public std::runtime_error {
public:
  Error(ErrorKind kind, std::string file, std::string place, std::string reason);
  ErrorKind kind() const noexcept { return kind_; }
  const std::string& file() const noexcept { return file_; }
  const std::string& place() const noexcept { return place_; }
  const std::string& reason() const noexcept { return reason_; }

private:
  ErrorKind kind_;
  std::string file_, place_, reason_;
};

// Shorthands for the common kinds.
[[noreturn]] void throw_bad_input(const std::string& file, const std::string& place,
                                  const std::string& reason);
[[noreturn]] void throw_usage(const std::string& reason);
[[noreturn]] void throw_numerical(const std::string& file, const std::string& place,
                                  const std::string& reason);

} // namespace sg
