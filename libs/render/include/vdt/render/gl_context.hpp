// An OpenGL ES 3 context through EGL with an explicit platform, never eglGetDisplay(EGL_DEFAULT_DISPLAY)
// (which picks X11 whenever DISPLAY is set). `automatic` opens a hardware EGL device if there is one
// (EGL_EXT_platform_device, a device without EGL_MESA_device_software), else Mesa's surfaceless platform (llvmpipe
// without a GPU). The context is made current without a surface (EGL_KHR_surfaceless_context); drawing goes to
// an FBO. A context is current on the thread that created it.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace vdt::render {

enum class EglPlatform { automatic, device, surfaceless };
EglPlatform egl_platform_from(const std::string& name);  // "auto", "device", "surfaceless"

class GlError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct GlInfo {
  std::string platform;  // "device" or "surfaceless"
  std::string device;    // the EGL device's extensions, or the DRM file, when known
  std::string vendor, renderer, version;
  bool software = false;  // llvmpipe / softpipe / swrast
};

class GlContext {
 public:
  explicit GlContext(EglPlatform platform = EglPlatform::automatic);
  ~GlContext();
  GlContext(const GlContext&) = delete;
  GlContext& operator=(const GlContext&) = delete;
  const GlInfo& info() const { return info_; }
  void make_current();

 private:
  struct Egl;
  std::unique_ptr<Egl> egl_;
  GlInfo info_;
};

}  // namespace vdt::render
