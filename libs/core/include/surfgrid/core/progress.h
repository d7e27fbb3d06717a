// Progress: a one-line progress indicator on stderr, shown only when stderr is a terminal.
//
// Tools are quiet by default; long work (smoothing, fitting, batch gridding) calls update()
// with a short status; it is redrawn in place at most ~10 times a second and erased by done().
// When stderr is not a terminal (Make, CI, pipes) every call is a no-op.
#pragma once

#include <chrono>
#include <string>

namespace sg {

class Progress {
public:
  explicit Progress(std::string label);
  ~Progress();
  void update(const std::string& status);
  void done();
  bool enabled() const { return enabled_; }

private:
  std::string label_;
  bool enabled_ = false;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_{};
};

} // namespace sg
