#pragma once
// The viewer's input and clock, apart from the window: GLFW feeds them in the
// app, scripts feed them in tests (headless, with a synthetic clock).
namespace macchia::app {

struct InputState {
  bool forward = false, back = false, left = false, right = false;
  bool up = false, down = false, fast = false;
  double turnDeg = 0, lookDeg = 0; // mouse: heading and pitch change this frame
  bool toggleWalk = false;         // edge-triggered
  bool screenshot = false;
  bool quit = false;
};

class InputSource {
public:
  virtual ~InputSource() = default;
  virtual InputState poll() = 0;
};

class Clock {
public:
  virtual ~Clock() = default;
  virtual double seconds() = 0;
};

} // namespace macchia::app
