// Shared by the harnesses: what a reader may do with any input. It returns a value that passes
// its own checks, or throws sg::Error of kind BadInput (the documented exit 2) with a message
// naming the file. Anything else (another exception, another error kind, a crash, a sanitizer
// report, an accepted value that breaks the format's rules) is a finding: abort.
#pragma once

#include "surfgrid/core/error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace sg::fuzz {

[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "FUZZ FINDING: %s\n", what.c_str());
  std::abort();
}

inline void check(bool ok, const std::string& what) {
  if (!ok) finding(what);
}

/// A reader's refusal: kind BadInput, the file named, one line.
inline void check_refusal(const sg::Error& e, const std::string& file,
                          sg::ErrorKind kind = sg::ErrorKind::BadInput) {
  const std::string what = e.what();
  check(e.kind() == kind, "wrong error kind " + std::to_string(int(e.kind())) + ": " + what);
  check(what.find(file) != std::string::npos, "message does not name the file: " + what);
  check(what.find('\n') == std::string::npos, "message is not one line: " + what);
}

} // namespace sg::fuzz
