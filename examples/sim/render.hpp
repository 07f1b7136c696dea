#pragma once
/// @file render.hpp
/// Headless rendering of a MuJoCo scene (biped_sim --render): MuJoCo 2.2.2's own renderer (mjr_)
/// into its offscreen framebuffer, on an OpenGL context from EGL on Mesa's surfaceless platform
/// (no display, no X server, no window: Debian's libegl-dev + libegl-mesa0 + libgl1-mesa-dri,
/// software rasterised by llvmpipe). A tracking camera follows one body. Frames are written as
/// binary PPM files (scripts/frames_to_gif.py makes a GIF and a strip of them).
///
/// Built only when CMake finds EGL (SPWBC_SIM_RENDER); otherwise available() is false and a
/// Renderer reports that in error(). Example infrastructure: it allocates; not part of include/.
#include <memory>
#include <string>

struct mjModel_;
struct mjData_;

namespace spwbc::sim {

struct RenderSettings {
  int width = 480, height = 360;  ///< pixels
  int track_body = 1;             ///< MuJoCo body the camera follows (1: the floating base)
  double distance = 3.2;          ///< camera distance to the tracked body [m]
  double azimuth = 120;           ///< [deg], MuJoCo's convention (90: looking along +y)
  double elevation = -12;         ///< [deg]
};

class Renderer {
 public:
  static bool available();  ///< built with EGL
  Renderer(const mjModel_* m, const RenderSettings& settings = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  bool ok() const;
  const std::string& error() const;
  /// Renders the scene of `d` and writes it to `path` (binary PPM). False (error() set) on failure,
  /// including a frame of one colour only (nothing was drawn).
  bool writeFrame(const mjData_* d, const std::string& path);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace spwbc::sim
