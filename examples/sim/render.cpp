// Headless MuJoCo rendering on an EGL (Mesa surfaceless) OpenGL context: render.hpp.
#include "render.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#ifdef SPWBC_SIM_RENDER
#include <EGL/egl.h>
#include <EGL/eglext.h>
#endif

namespace spwbc::sim {

struct Renderer::Impl {
  std::string error;
  bool ok = false;
  const mjModel* m = nullptr;
  RenderSettings s;
  mjvScene scene{};
  mjvCamera camera{};
  mjvOption option{};
  mjrContext context{};
  std::vector<unsigned char> rgb;
#ifdef SPWBC_SIM_RENDER
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext egl = EGL_NO_CONTEXT;
#endif
};

bool Renderer::available() {
#ifdef SPWBC_SIM_RENDER
  return true;
#else
  return false;
#endif
}

Renderer::Renderer(const mjModel_* m, const RenderSettings& settings) : impl_(std::make_unique<Impl>()) {
  Impl& r = *impl_;
  r.m = m;
  r.s = settings;
#ifndef SPWBC_SIM_RENDER
  r.error = "built without rendering (CMake found no EGL: apt install libegl-dev libegl-mesa0 libgl1-mesa-dri)";
#else
  // An OpenGL context without any display: Mesa's surfaceless EGL platform, else the default one.
  auto platform = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (platform) r.display = platform(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (r.display == EGL_NO_DISPLAY) r.display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  EGLint major = 0, minor = 0;
  if (r.display == EGL_NO_DISPLAY || !eglInitialize(r.display, &major, &minor)) {
    r.error = "eglInitialize failed (is libegl-mesa0 installed?)";
    return;
  }
  const EGLint attributes[] = {EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_DEPTH_SIZE, 24,
                               EGL_SURFACE_TYPE, EGL_PBUFFER_BIT, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config{};
  EGLint n = 0;
  if (!eglChooseConfig(r.display, attributes, &config, 1, &n) || n < 1 || !eglBindAPI(EGL_OPENGL_API)) {
    r.error = "no EGL configuration with desktop OpenGL";
    return;
  }
  r.egl = eglCreateContext(r.display, config, EGL_NO_CONTEXT, nullptr);
  if (r.egl == EGL_NO_CONTEXT || !eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, r.egl)) {
    r.error = "no current EGL OpenGL context";
    return;
  }
  mjv_defaultScene(&r.scene);
  mjv_defaultCamera(&r.camera);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.context);
  mjv_makeScene(m, &r.scene, 2000);
  mjr_makeContext(m, &r.context, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.context);
  if (r.context.currentBuffer != mjFB_OFFSCREEN || r.context.offWidth < r.s.width || r.context.offHeight < r.s.height) {
    r.error = "MuJoCo's offscreen buffer (visual/global offwidth, offheight) is smaller than the frame";
    return;
  }
  r.camera.type = mjCAMERA_TRACKING;
  r.camera.trackbodyid = r.s.track_body;
  r.camera.distance = r.s.distance;
  r.camera.azimuth = r.s.azimuth;
  r.camera.elevation = r.s.elevation;
  r.rgb.resize(std::size_t(3 * r.s.width * r.s.height));
  r.ok = true;
#endif
}

Renderer::~Renderer() {
#ifdef SPWBC_SIM_RENDER
  Impl& r = *impl_;
  if (r.egl != EGL_NO_CONTEXT) {
    mjr_freeContext(&r.context);
    mjv_freeScene(&r.scene);
    eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(r.display, r.egl);
  }
  if (r.display != EGL_NO_DISPLAY) eglTerminate(r.display);
#endif
}

bool Renderer::ok() const { return impl_->ok; }
const std::string& Renderer::error() const { return impl_->error; }

bool Renderer::writeFrame(const mjData_* d, const std::string& path) {
  Impl& r = *impl_;
  if (!r.ok) return false;
  const mjrRect viewport{0, 0, r.s.width, r.s.height};
  mjv_updateScene(r.m, const_cast<mjData*>(d), &r.option, nullptr, &r.camera, mjCAT_ALL, &r.scene);
  mjr_render(viewport, &r.scene, &r.context);
  mjr_readPixels(r.rgb.data(), nullptr, viewport, &r.context);
  const auto [lo, hi] = std::minmax_element(r.rgb.begin(), r.rgb.end());
  if (*lo == *hi) {
    r.error = "the rendered frame is of one colour (nothing drawn)";
    return false;
  }
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) {
    r.error = "cannot write " + path;
    return false;
  }
  std::fprintf(f, "P6\n%d %d\n255\n", r.s.width, r.s.height);
  const std::size_t row = std::size_t(3 * r.s.width);
  for (int y = r.s.height - 1; y >= 0; --y) std::fwrite(r.rgb.data() + row * std::size_t(y), 1, row, f);  // OpenGL rows bottom-up
  std::fclose(f);
  return true;
}

}  // namespace spwbc::sim
