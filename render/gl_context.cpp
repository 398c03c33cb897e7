#include "render/gl_context.hpp"

#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <stdexcept>

namespace macchia::render {

struct OffscreenContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  int version = 0;
};

namespace {
std::string eglError(const char* what) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04x)", what, eglGetError());
  return buf;
}
} // namespace

OffscreenContext::OffscreenContext()
    : impl_(std::make_unique<Impl>()) {
  auto& d = impl_->display;
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless"))
    d = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (d == EGL_NO_DISPLAY) d = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (d == EGL_NO_DISPLAY)
    throw std::runtime_error("render: no EGL display (is Mesa's libegl-mesa0 installed?)");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(d, &major, &minor))
    throw std::runtime_error("render: " + eglError("eglInitialize"));
  if (!eglBindAPI(EGL_OPENGL_API))
    throw std::runtime_error("render: " + eglError("eglBindAPI(OpenGL)"));
  // Pbuffer-capable configs only: without this no config matches on Mesa's
  // surfaceless platform and epoxy aborts intermittently.
  const EGLint attrs[] = {EGL_SURFACE_TYPE,
                          EGL_PBUFFER_BIT,
                          EGL_RENDERABLE_TYPE,
                          EGL_OPENGL_BIT,
                          EGL_RED_SIZE,
                          8,
                          EGL_GREEN_SIZE,
                          8,
                          EGL_BLUE_SIZE,
                          8,
                          EGL_NONE};
  EGLConfig config = nullptr;
  EGLint n = 0;
  if (!eglChooseConfig(d, attrs, &config, 1, &n) || n < 1)
    throw std::runtime_error("render: " + eglError("eglChooseConfig (no OpenGL pbuffer config)"));
  for (const auto& [maj, min] : {std::pair{4, 5}, std::pair{4, 3}, std::pair{4, 1}}) {
    const EGLint ctx[] = {EGL_CONTEXT_MAJOR_VERSION,
                          maj,
                          EGL_CONTEXT_MINOR_VERSION,
                          min,
                          EGL_CONTEXT_OPENGL_PROFILE_MASK,
                          EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                          EGL_NONE};
    impl_->context = eglCreateContext(d, config, EGL_NO_CONTEXT, ctx);
    if (impl_->context != EGL_NO_CONTEXT) break;
  }
  if (impl_->context == EGL_NO_CONTEXT)
    throw std::runtime_error("render: " + eglError("eglCreateContext (OpenGL 4.1+ core)"));
  makeCurrent();
  impl_->version = epoxy_gl_version();
}

OffscreenContext::~OffscreenContext() {
  if (impl_->display != EGL_NO_DISPLAY) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
    eglTerminate(impl_->display);
  }
}

void OffscreenContext::makeCurrent() {
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context))
    throw std::runtime_error("render: " + eglError("eglMakeCurrent"));
}

std::string OffscreenContext::renderer() const {
  return std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", OpenGL " +
         reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

int OffscreenContext::glVersion() const {
  return impl_->version;
}

} // namespace macchia::render
