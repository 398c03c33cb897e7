#include "render/gl_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace macchia::render {

GlObject makeBuffer() {
  GLuint id = 0;
  glGenBuffers(1, &id);
  return {id, [](GLuint i) { glDeleteBuffers(1, &i); }};
}
GlObject makeVertexArray() {
  GLuint id = 0;
  glGenVertexArrays(1, &id);
  return {id, [](GLuint i) { glDeleteVertexArrays(1, &i); }};
}
GlObject makeTexture() {
  GLuint id = 0;
  glGenTextures(1, &id);
  return {id, [](GLuint i) { glDeleteTextures(1, &i); }};
}
GlObject makeFramebuffer() {
  GLuint id = 0;
  glGenFramebuffers(1, &id);
  return {id, [](GLuint i) { glDeleteFramebuffers(1, &i); }};
}
GlObject makeRenderbuffer() {
  GLuint id = 0;
  glGenRenderbuffers(1, &id);
  return {id, [](GLuint i) { glDeleteRenderbuffers(1, &i); }};
}

namespace {
GLuint compile(const char* name, GLenum stage, const char* src) {
  const GLuint s = glCreateShader(stage);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetShaderiv(s, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetShaderInfoLog(s, len, nullptr, log.data());
    glDeleteShader(s);
    throw std::runtime_error(std::string("render: shader ") + name + " does not compile: " + log);
  }
  return s;
}
} // namespace

GlObject makeProgram(const char* name, const char* vertex, const char* fragment,
                     const char* geometry) {
  const GLuint p = glCreateProgram();
  std::vector<GLuint> shaders{compile(name, GL_VERTEX_SHADER, vertex),
                              compile(name, GL_FRAGMENT_SHADER, fragment)};
  if (geometry) shaders.push_back(compile(name, GL_GEOMETRY_SHADER, geometry));
  for (GLuint s : shaders)
    glAttachShader(p, s);
  glLinkProgram(p);
  for (GLuint s : shaders)
    glDeleteShader(s);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    GLint len = 0;
    glGetProgramiv(p, GL_INFO_LOG_LENGTH, &len);
    std::string log(std::size_t(std::max(len, 1)), '\0');
    glGetProgramInfoLog(p, len, nullptr, log.data());
    glDeleteProgram(p);
    throw std::runtime_error(std::string("render: program ") + name + " does not link: " + log);
  }
  return {p, [](GLuint i) { glDeleteProgram(i); }};
}

GLint uniform(GLuint program, const char* name) {
  return glGetUniformLocation(program, name);
}

RenderTarget::RenderTarget(int width, int height, int samples)
    : w_(width)
    , h_(height)
    , samples_(samples) {
  msFbo_ = makeFramebuffer();
  msColour_ = makeRenderbuffer();
  msDepth_ = makeRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, msColour_.id());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_SRGB8_ALPHA8, width, height);
  glBindRenderbuffer(GL_RENDERBUFFER, msDepth_.id());
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT32F, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, msFbo_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, msColour_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, msDepth_.id());
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: the multisampled framebuffer is incomplete");
  fbo_ = makeFramebuffer();
  colour_ = makeRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, colour_.id());
  glRenderbufferStorage(GL_RENDERBUFFER, GL_SRGB8_ALPHA8, width, height);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_.id());
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_.id());
  depth_ = makeRenderbuffer();
  glBindRenderbuffer(GL_RENDERBUFFER, depth_.id());
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth_.id());
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: the resolve framebuffer is incomplete");
}

void RenderTarget::bind() const {
  glBindFramebuffer(GL_FRAMEBUFFER, msFbo_.id());
  glViewport(0, 0, w_, h_);
}

std::string RenderTarget::readPixels() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msFbo_.id());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_.id());
  glBlitFramebuffer(0, 0, w_, h_, 0, 0, w_, h_, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.id());
  std::string rgba(std::size_t(w_) * h_ * 4, '\0');
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w_, h_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  // GL's rows run bottom up; images top down.
  std::string flipped(rgba.size(), '\0');
  const std::size_t row = std::size_t(w_) * 4;
  for (int y = 0; y < h_; ++y)
    std::copy_n(rgba.data() + std::size_t(h_ - 1 - y) * row, row,
                flipped.data() + std::size_t(y) * row);
  return flipped;
}

std::vector<float> RenderTarget::readDepth() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, msFbo_.id());
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_.id());
  glBlitFramebuffer(0, 0, w_, h_, 0, 0, w_, h_, GL_DEPTH_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_.id());
  std::vector<float> d(std::size_t(w_) * h_);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w_, h_, GL_DEPTH_COMPONENT, GL_FLOAT, d.data());
  std::vector<float> flipped(d.size()); // GL's rows run bottom up
  for (int y = 0; y < h_; ++y)
    std::copy_n(d.data() + std::size_t(h_ - 1 - y) * w_, w_, flipped.data() + std::size_t(y) * w_);
  return flipped;
}

std::vector<std::uint8_t> RenderTarget::readRgb() const {
  const std::string rgba = readPixels();
  std::vector<std::uint8_t> rgb(std::size_t(w_) * h_ * 3);
  for (std::size_t i = 0; i < std::size_t(w_) * h_; ++i)
    for (int c = 0; c < 3; ++c)
      rgb[i * 3 + std::size_t(c)] = std::uint8_t(rgba[i * 4 + std::size_t(c)]);
  return rgb;
}

void beginShadowCasters(unsigned fbo, int mapSize) {
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glViewport(0, 0, mapSize, mapSize);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_CULL_FACE); // leaves are open surfaces, boxes closed: either face casts
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
}

void endShadowCasters() {
  glDisable(GL_POLYGON_OFFSET_FILL);
}

MeshGpu uploadMesh(const std::vector<float>& vertices, const std::vector<std::uint32_t>& indices,
                   std::initializer_list<int> sizes, std::initializer_list<int> locations) {
  MeshGpu m;
  m.vao = makeVertexArray();
  m.vbo = makeBuffer();
  m.ibo = makeBuffer();
  glBindVertexArray(m.vao.id());
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo.id());
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ibo.id());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
               indices.data(), GL_STATIC_DRAW);
  int stride = 0;
  for (int s : sizes)
    stride += s;
  int offset = 0;
  GLuint location = 0;
  auto at = locations.begin();
  for (int s : sizes) {
    if (at != locations.end()) location = GLuint(*at++);
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, s, GL_FLOAT, GL_FALSE, GLsizei(stride * sizeof(float)),
                          reinterpret_cast<void*>(std::uintptr_t(offset) * sizeof(float)));
    offset += s;
    ++location;
  }
  m.count = GLsizei(indices.size());
  return m;
}

float maxAnisotropy();

GlObject textureArray(int w, int h, const std::vector<const std::uint8_t*>& layers, int channels,
                      bool srgb) {
  GlObject t = makeTexture();
  glBindTexture(GL_TEXTURE_2D_ARRAY, t.id());
  const int levels = 1 + int(std::floor(std::log2(std::max(w, h))));
  glTexStorage3D(GL_TEXTURE_2D_ARRAY, levels, srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, w, h,
                 GLsizei(layers.size()));
  std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4);
  for (std::size_t l = 0; l < layers.size(); ++l) {
    for (std::size_t i = 0; i < std::size_t(w) * h; ++i)
      for (int c = 0; c < 4; ++c)
        rgba[i * 4 + std::size_t(c)] =
            c < channels ? layers[l][i * std::size_t(channels) + std::size_t(c)] : 255;
    glTexSubImage3D(GL_TEXTURE_2D_ARRAY, 0, 0, 0, GLint(l), w, h, 1, GL_RGBA, GL_UNSIGNED_BYTE,
                    rgba.data());
  }
  glGenerateMipmap(GL_TEXTURE_2D_ARRAY);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
  glTexParameteri(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameterf(GL_TEXTURE_2D_ARRAY, GL_TEXTURE_MAX_ANISOTROPY, maxAnisotropy());
  return t;
}

// Anisotropic filtering where the GPU has it. Mesa's software rasterisers
// (llvmpipe) take seconds a frame with it, so they filter isotropically.
float maxAnisotropy() {
  static const float a = [] {
    const std::string r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    if (r.find("llvmpipe") != std::string::npos || r.find("softpipe") != std::string::npos)
      return 1.0f;
    GLfloat m = 1.0f;
    if (epoxy_gl_version() >= 46 || epoxy_has_gl_extension("GL_ARB_texture_filter_anisotropic") ||
        epoxy_has_gl_extension("GL_EXT_texture_filter_anisotropic"))
      glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &m);
    return std::min(m, 8.0f);
  }();
  return a;
}

GpuTimer::GpuTimer() {
  for (auto& q : queries_) {
    GLuint id = 0;
    glGenQueries(1, &id);
    q = GlObject(id, [](GLuint i) { glDeleteQueries(1, &i); });
  }
}

void GpuTimer::begin() {
  glBeginQuery(GL_TIME_ELAPSED, queries_[next_].id());
}

void GpuTimer::end() {
  glEndQuery(GL_TIME_ELAPSED);
  // The previous query, if finished, is read before this one takes its turn.
  lastMs(false);
  pending_ = next_;
  next_ = 1 - next_;
}

double GpuTimer::lastMs(bool wait) {
  if (pending_ < 0) return lastMs_;
  const GLuint q = queries_[pending_].id();
  GLint ready = 0;
  if (!wait) glGetQueryObjectiv(q, GL_QUERY_RESULT_AVAILABLE, &ready);
  if (wait || ready) {
    GLuint64 ns = 0;
    glGetQueryObjectui64v(q, GL_QUERY_RESULT, &ns);
    lastMs_ = double(ns) * 1e-6;
    pending_ = -1;
  }
  return lastMs_;
}

} // namespace macchia::render
