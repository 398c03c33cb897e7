#pragma once
// Small RAII wrappers and helpers over OpenGL objects (epoxy).
#include <cstdint>
#include <epoxy/gl.h>
#include <string>
#include <utility>
#include <vector>

namespace macchia::render {

class GlObject {
public:
  using Deleter = void (*)(GLuint);
  GlObject() = default;
  GlObject(GLuint id, Deleter d)
      : id_(id)
      , del_(d) {}
  GlObject(GlObject&& o) noexcept
      : id_(std::exchange(o.id_, 0))
      , del_(o.del_) {}
  GlObject& operator=(GlObject&& o) noexcept {
    reset();
    id_ = std::exchange(o.id_, 0);
    del_ = o.del_;
    return *this;
  }
  ~GlObject() { reset(); }
  GLuint id() const { return id_; }
  void reset() {
    if (id_ && del_) del_(id_);
    id_ = 0;
  }

private:
  GLuint id_ = 0;
  Deleter del_ = nullptr;
};

GlObject makeBuffer();
GlObject makeVertexArray();
GlObject makeTexture();
GlObject makeFramebuffer();
GlObject makeRenderbuffer();

// Compiles and links; throws std::runtime_error with the GL log and the stage name.
GlObject makeProgram(const char* name, const char* vertex, const char* fragment,
                     const char* geometry = nullptr);

GLint uniform(GLuint program, const char* name);

// A mesh on the GPU: interleaved float vertices (attribute i at location i with
// sizes[i] floats) and 32-bit indices, recorded in its vertex array.
struct MeshGpu {
  GlObject vao, vbo, ibo;
  GLsizei count = 0; // indices
};
// Casters into the sun's depth map (`fbo`, a `mapSize` square): depth test
// and writes on, both faces drawn, the casters' depth bias. endShadowCasters
// takes the bias off.
void beginShadowCasters(unsigned fbo, int mapSize);
void endShadowCasters();

// Interleaved float attributes of `sizes` components at locations 0, 1, ...
// or at `locations` where given.
MeshGpu uploadMesh(const std::vector<float>& vertices, const std::vector<std::uint32_t>& indices,
                   std::initializer_list<int> sizes, std::initializer_list<int> locations = {});

// An RGBA8 (or sRGB8_A8) 2D texture array with mipmaps from `channels`-channel
// layers of w x h; missing channels read 255. Trilinear, anisotropic where the
// GPU has it.
GlObject textureArray(int w, int h, const std::vector<const std::uint8_t*>& layers, int channels,
                      bool srgb);
// The anisotropy used: 1 on Mesa's software rasterisers (seconds a frame with it).
float maxAnisotropy();

// GPU time of the commands between begin() and end(), read without stalling:
// a later frame collects it (timer queries), so drawing never waits for the GPU.
class GpuTimer {
public:
  GpuTimer();
  void begin();
  void end();
  // The newest finished measurement in milliseconds (0 until one is ready); `wait`
  // blocks for the last one (for one-shot renders that read pixels anyway).
  double lastMs(bool wait = false);

private:
  GlObject queries_[2];
  int next_ = 0, pending_ = -1;
  double lastMs_ = 0;
};

// A colour + depth target, multisampled, resolved into a single-sample one for reading.
class RenderTarget {
public:
  RenderTarget(int width, int height, int samples);
  void bind() const;
  // Resolves and reads RGBA8 rows top to bottom (sRGB-encoded colour).
  std::string readPixels() const;
  // The same, as tightly packed RGB bytes (what PNGs and comparisons take).
  std::vector<std::uint8_t> readRgb() const;
  // The depth buffer (one sample per pixel), rows top to bottom.
  std::vector<float> readDepth() const;
  int width() const { return w_; }
  int height() const { return h_; }

private:
  int w_, h_, samples_;
  GlObject msFbo_, msColour_, msDepth_, fbo_, colour_, depth_;
};

} // namespace macchia::render
