#include "vdt/render/gl_context.hpp"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GLES3/gl3.h>

#include <cstring>
#include <vector>

namespace vdt::render {
namespace {

bool has_extension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = std::strstr(list, name); p; p = std::strstr(p + 1, name))
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string egl_error(const char* what) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s failed (EGL error 0x%04X)", what, static_cast<unsigned>(eglGetError()));
  return buf;
}

template <class F>
F proc(const char* name) {
  return reinterpret_cast<F>(eglGetProcAddress(name));
}

}  // namespace

EglPlatform egl_platform_from(const std::string& name) {
  if (name == "auto") return EglPlatform::automatic;
  if (name == "device") return EglPlatform::device;
  if (name == "surfaceless") return EglPlatform::surfaceless;
  throw std::invalid_argument("unknown EGL platform '" + name + "' (auto, device, surfaceless)");
}

struct GlContext::Egl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ~Egl() {
    if (display != EGL_NO_DISPLAY) {
      eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
      eglTerminate(display);
    }
  }
};

GlContext::GlContext(EglPlatform platform) : egl_(std::make_unique<Egl>()) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto get_platform_display = proc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
  if (!get_platform_display) throw GlError("EGL has no eglGetPlatformDisplayEXT: an explicit platform is impossible");

  // A hardware device first (unless surfaceless is asked for): a device that is not Mesa's software one.
  if (platform != EglPlatform::surfaceless && has_extension(client, "EGL_EXT_device_enumeration") &&
      has_extension(client, "EGL_EXT_platform_device")) {
    auto query_devices = proc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto query_string = proc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    EGLint count = 0;
    if (query_devices && query_string && query_devices(0, nullptr, &count) == EGL_TRUE && count > 0) {
      std::vector<EGLDeviceEXT> devices(static_cast<std::size_t>(count));
      query_devices(count, devices.data(), &count);
      for (EGLint i = 0; i < count && egl_->display == EGL_NO_DISPLAY; ++i) {
        const char* ext = query_string(devices[static_cast<std::size_t>(i)], EGL_EXTENSIONS);
        const bool software = has_extension(ext, "EGL_MESA_device_software");
        if (software && platform == EglPlatform::automatic) continue;  // llvmpipe: surfaceless is the plain way
        EGLDisplay d = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[static_cast<std::size_t>(i)], nullptr);
        if (d != EGL_NO_DISPLAY && eglInitialize(d, nullptr, nullptr) == EGL_TRUE) {
          egl_->display = d;
          info_.platform = "device";
          info_.device = ext ? ext : "";
          if (has_extension(ext, "EGL_EXT_device_drm")) {
            const char* file = query_string(devices[static_cast<std::size_t>(i)], EGL_DRM_DEVICE_FILE_EXT);
            if (file) info_.device = file;
          }
        }
      }
    }
    if (egl_->display == EGL_NO_DISPLAY && platform == EglPlatform::device)
      throw GlError("no EGL device could be opened (EGL_EXT_platform_device)");
  }
  if (egl_->display == EGL_NO_DISPLAY) {
    if (!has_extension(client, "EGL_MESA_platform_surfaceless"))
      throw GlError("no EGL hardware device and no EGL_MESA_platform_surfaceless: cannot render headless");
    EGLDisplay d = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d == EGL_NO_DISPLAY || eglInitialize(d, nullptr, nullptr) != EGL_TRUE)
      throw GlError(egl_error("eglInitialize on the surfaceless platform"));
    egl_->display = d;
    info_.platform = "surfaceless";
  }
  if (!has_extension(eglQueryString(egl_->display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
    throw GlError("the EGL display lacks EGL_KHR_surfaceless_context");
  if (eglBindAPI(EGL_OPENGL_ES_API) != EGL_TRUE) throw GlError(egl_error("eglBindAPI(OpenGL ES)"));
  // Surface type 0: any config will do, as nothing is drawn to an EGL surface (the default asks for windows,
  // which the surfaceless platform has none of).
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_ES3_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint configs = 0;
  if (eglChooseConfig(egl_->display, config_attribs, &config, 1, &configs) != EGL_TRUE || configs < 1)
    throw GlError(egl_error("eglChooseConfig (OpenGL ES 3)"));
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 0, EGL_NONE};
  egl_->context = eglCreateContext(egl_->display, config, EGL_NO_CONTEXT, context_attribs);
  if (egl_->context == EGL_NO_CONTEXT) throw GlError(egl_error("eglCreateContext (OpenGL ES 3.0)"));
  make_current();
  const auto str = [](GLenum e) {
    const auto* s = glGetString(e);
    return std::string(s ? reinterpret_cast<const char*>(s) : "");
  };
  info_.vendor = str(GL_VENDOR);
  info_.renderer = str(GL_RENDERER);
  info_.version = str(GL_VERSION);
  info_.software = info_.renderer.find("llvmpipe") != std::string::npos ||
                   info_.renderer.find("softpipe") != std::string::npos ||
                   info_.renderer.find("swrast") != std::string::npos;
}

GlContext::~GlContext() = default;

void GlContext::make_current() {
  if (eglMakeCurrent(egl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl_->context) != EGL_TRUE)
    throw GlError(egl_error("eglMakeCurrent (surfaceless)"));
}

}  // namespace vdt::render
