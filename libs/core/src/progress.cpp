#include "surfgrid/core/progress.h"

#include <cstdio>
#include <unistd.h> // isatty

namespace sg {

Progress::Progress(std::string label) : label_(std::move(label)), enabled_(::isatty(2) == 1) {}

Progress::~Progress() {
  done();
}

void Progress::update(const std::string& status) {
  if (!enabled_) return;
  auto now = std::chrono::steady_clock::now();
  if (shown_ && now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  std::fprintf(stderr, "\r\033[K%s: %s", label_.c_str(), status.c_str());
  std::fflush(stderr);
  shown_ = true;
}

void Progress::done() {
  if (!enabled_ || !shown_) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  shown_ = false;
}

} // namespace sg
