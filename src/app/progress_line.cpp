#include "app/progress_line.hpp"

#include <cstdio>
#include <unistd.h>

namespace macchia::app {

ProgressLine::ProgressLine()
    : tty_(::isatty(STDERR_FILENO)) {}

void ProgressLine::update(const std::string& stage, double fraction) {
  const int pct = int(fraction * 100.0 + 0.5);
  if (stage != stage_) {
    if (!stage_.empty() && tty_) std::fprintf(stderr, "\n");
    stage_ = stage;
    lastPercent_ = -1;
    if (!tty_) std::fprintf(stderr, "  %s ...\n", stage.c_str());
  }
  if (tty_ && pct != lastPercent_) {
    std::fprintf(stderr, "\r  %-14s %3d%%", stage.c_str(), pct);
    std::fflush(stderr);
  }
  lastPercent_ = pct;
}

void ProgressLine::done() {
  if (tty_ && !stage_.empty()) std::fprintf(stderr, "\n");
  stage_.clear();
}

} // namespace macchia::app
