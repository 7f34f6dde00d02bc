// Draws the scene with OpenGL ES 3 into an offscreen framebuffer and reads it back: terrain, grid, vertiport,
// buildings, the route, both trails, the twin (solid) and the aircraft (a translucent ghost), rotors tilted and
// spinning with the state. One or two eyes per frame (viewports of one framebuffer).
#pragma once

#include <opencv2/core.hpp>

#include <memory>
#include <vector>

#include "vdt/render/camera.hpp"
#include "vdt/render/gl_context.hpp"
#include "vdt/render/scene_state.hpp"
#include "vdt/render/vehicle_model.hpp"
#include "vdt/render/world_model.hpp"

namespace vdt::render {

class SceneRenderer {
 public:
  // The context must be current on this thread for the renderer's whole life.
  SceneRenderer(GlContext& context, const VehicleModel& vehicle, const WorldModel& world, int width, int height);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Renders the eyes and reads the frame back into rgba (CV_8UC4, width x height, top row first).
  void render(const SceneState& scene, const std::vector<EyeView>& eyes, cv::Mat& rgba);
  // The baseline of the benchmark: clear and read back the same framebuffer, nothing drawn.
  void clear_and_read(cv::Mat& rgba);
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  struct Gl;
  std::unique_ptr<Gl> gl_;
  int width_, height_;
};

}  // namespace vdt::render
