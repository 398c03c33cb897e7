#include "render/gl_util.hpp"

#include <algorithm>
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

std::vector<std::uint8_t> RenderTarget::readRgb() const {
  const std::string rgba = readPixels();
  std::vector<std::uint8_t> rgb(std::size_t(w_) * h_ * 3);
  for (std::size_t i = 0; i < std::size_t(w_) * h_; ++i)
    for (int c = 0; c < 3; ++c)
      rgb[i * 3 + std::size_t(c)] = std::uint8_t(rgba[i * 4 + std::size_t(c)]);
  return rgb;
}

} // namespace macchia::render
