// A headless OpenGL 3.3+ core context through EGL, with no display server: Mesa's surfaceless
// platform first (llvmpipe here, a Mesa GPU driver where there is one), then the device
// platform (e.g. NVIDIA's EGL). The only place, with depth_renderer, that includes EGL/GL.
// Sets LP_NUM_THREADS=0 (llvmpipe on the calling thread) unless the environment already sets it.
// Owns the display connection and the context (RAII). Current on the creating thread only:
// one context per thread, as GL requires.
#pragma once

#include <memory>
#include <string>

#include "common/util/status.h"

namespace cfsnav::actor::env::render {

class EglContext {
 public:
  static Expected<std::unique_ptr<EglContext>> Create();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  Status MakeCurrent();
  // "platform: GL_RENDERER (GL_VERSION)", for the logs.
  const std::string& description() const { return description_; }
  // Whether GL_RENDERER is one of Mesa's CPU rasterisers (llvmpipe, softpipe, swrast): no GPU.
  bool software() const { return software_; }

 private:
  EglContext() = default;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
  bool software_ = false;
};

// "eglCreateContext failed: EGL error 0x3003 (EGL_BAD_ALLOC)" for the current EGL error.
std::string EglErrorText(const char* call);

}  // namespace cfsnav::actor::env::render
