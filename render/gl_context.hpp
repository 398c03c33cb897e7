#pragma once
#include <memory>
#include <string>

namespace macchia::render {

// An OpenGL 4.x core context with no display: EGL's surfaceless platform
// (Mesa llvmpipe on machines without a GPU), loaded through libepoxy. Drawing
// goes to framebuffer objects. Throws std::runtime_error when no context can
// be made (the message says what EGL answered).
class OffscreenContext {
public:
  OffscreenContext();
  ~OffscreenContext();
  OffscreenContext(const OffscreenContext&) = delete;
  OffscreenContext& operator=(const OffscreenContext&) = delete;

  void makeCurrent();
  std::string renderer() const; // GL_RENDERER, GL_VERSION
  int glVersion() const;        // e.g. 45

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace macchia::render
