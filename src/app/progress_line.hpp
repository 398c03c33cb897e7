#pragma once
#include <string>

namespace macchia::app {

// One status line on stderr for the running stage, redrawn in place on a
// terminal (and only start/end lines otherwise, so logs stay readable).
class ProgressLine {
public:
  ProgressLine();
  void update(const std::string& stage, double fraction);
  void done();

private:
  bool tty_;
  std::string stage_;
  int lastPercent_ = -1;
};

} // namespace macchia::app
