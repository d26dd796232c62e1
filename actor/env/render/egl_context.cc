#include "actor/env/render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES
#include <GL/glcorearb.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

namespace cfsnav::actor::env::render {
namespace {

const char* EglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS:
      return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED:
      return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS:
      return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC:
      return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE:
      return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG:
      return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT:
      return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY:
      return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH:
      return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER:
      return "EGL_BAD_PARAMETER";
    case EGL_BAD_SURFACE:
      return "EGL_BAD_SURFACE";
    default:
      return "unknown";
  }
}

// A display on the given platform, initialised, or EGL_NO_DISPLAY.
EGLDisplay TryPlatform(EGLenum platform, void* native) {
  EGLDisplay d = eglGetPlatformDisplay(platform, native, nullptr);
  if (d == EGL_NO_DISPLAY) return EGL_NO_DISPLAY;
  EGLint major = 0, minor = 0;
  if (eglInitialize(d, &major, &minor) != EGL_TRUE) return EGL_NO_DISPLAY;
  return d;
}

}  // namespace

std::string EglErrorText(const char* call) {
  const EGLint e = eglGetError();
  char buf[160];
  std::snprintf(buf, sizeof(buf), "%s failed: EGL error 0x%04x (%s)", call, static_cast<unsigned>(e), EglErrorName(e));
  return buf;
}

Expected<std::unique_ptr<EglContext>> EglContext::Create() {
  // llvmpipe otherwise starts a rendering thread per core; the actor is one thread by design
  // (docs/architecture.md, platform facts: LP_NUM_THREADS=0 keeps it on one core). An explicit setting wins.
  setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  std::unique_ptr<EglContext> ctx(new EglContext());
  std::string platform = "surfaceless";
  EGLDisplay display = TryPlatform(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY);
  if (display == EGL_NO_DISPLAY) {
    auto query = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
    if (query != nullptr) {
      EGLint count = 0;
      std::vector<EGLDeviceEXT> devices(16);
      if (query(static_cast<EGLint>(devices.size()), devices.data(), &count) == EGL_TRUE) {
        for (EGLint i = 0; i < count && display == EGL_NO_DISPLAY; ++i) {
          display = TryPlatform(EGL_PLATFORM_DEVICE_EXT, devices[i]);
          platform = "device " + std::to_string(i);
        }
      }
    }
  }
  if (display == EGL_NO_DISPLAY) {
    return Unavailable("no headless EGL display (surfaceless or device platform): " + EglErrorText("eglInitialize") +
                       "; install Mesa's EGL (libegl-mesa0, libgl1-mesa-dri) or a GPU driver's EGL");
  }
  ctx->display_ = display;
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) return Internal(EglErrorText("eglBindAPI(EGL_OPENGL_API)"));
  // EGL_SURFACE_TYPE defaults to windows, which a headless platform has none of.
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (eglChooseConfig(display, config_attribs, &config, 1, &configs) != EGL_TRUE || configs == 0) {
    return Internal(EglErrorText("eglChooseConfig(OpenGL)"));
  }
  const EGLint context_attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) return Internal(EglErrorText("eglCreateContext(OpenGL 3.3 core)"));
  ctx->context_ = context;
  CFSNAV_RETURN_IF_ERROR(ctx->MakeCurrent());
  const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  ctx->description_ = platform + ": " + renderer + " (" + reinterpret_cast<const char*>(glGetString(GL_VERSION)) + ")";
  for (const char* cpu : {"llvmpipe", "softpipe", "swrast"}) ctx->software_ |= renderer.find(cpu) != std::string::npos;
  return ctx;
}

Status EglContext::MakeCurrent() {
  if (eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_) != EGL_TRUE) {
    return Internal(EglErrorText("eglMakeCurrent(surfaceless)"));
  }
  return Status::Ok();
}

EglContext::~EglContext() {
  if (display_ == nullptr) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context_ != nullptr) eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace cfsnav::actor::env::render
