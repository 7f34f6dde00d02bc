// One frame from a SceneState to a JPEG, in two halves that may run on two threads:
//   render_gl (the GL thread): views for the viewpoint (mono or stereo, with the headset's pose if one is given),
//     the GL scene, the read-back into a RenderedFrame;
//   finish (any one thread): the HUD, the frame code (state sequence and stamp), the optional lens pre-warp,
//     TurboJPEG.
// render() runs both in turn (the sequential pipeline). OverlappedPipeline (overlapped_pipeline.hpp) runs them
// on two threads so that frame k+1 is drawn while frame k is encoded. Timings and wall-clock stamps of each
// stage are kept so that the service logs and sends them and the benchmarks report them.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vdt/render/camera.hpp"
#include "vdt/render/frame_code.hpp"
#include "vdt/render/gl_context.hpp"
#include "vdt/render/jpeg_encoder.hpp"
#include "vdt/render/lens_warp.hpp"
#include "vdt/render/scene_renderer.hpp"

namespace vdt::render {

struct PipelineSettings {
  bool stereo = false;
  int width = 1280;  // mono frame
  int height = 720;
  int eye_width = 960;  // stereo: the frame is 2 x eye_width by eye_height
  int eye_height = 1080;
  bool hud = true;
  // Stereo: the HUD is drawn once into an overlay and copied onto both eyes (it is the same picture in both, at
  // zero parallax), instead of being drawn twice. Off only for the benchmark's baseline.
  bool shared_hud = true;
  bool lens_warp = false;
  LensDistortion lens;
  int jpeg_quality = 80;
  ViewSettings view;
  StereoSettings stereo_settings;
  int frame_width() const { return stereo ? 2 * eye_width : width; }
  int frame_height() const { return stereo ? eye_height : height; }
};

struct StageTimes {
  double render_ms = 0, hud_ms = 0, warp_ms = 0, encode_ms = 0;
};

// Wall-clock stamps (ns since the epoch, the clock the state stamps and the browser use) of one frame's stages.
struct FrameStamps {
  std::int64_t picked_ns = 0;    // the scene was taken for this frame (render_gl began)
  std::int64_t rendered_ns = 0;  // the GL read-back was done
  std::int64_t encoded_ns = 0;   // the JPEG was done
};

std::int64_t wall_clock_now_ns();

// The GL half's product, the finishing half's input.
struct RenderedFrame {
  cv::Mat image;  // RGBA, top row first
  SceneState scene;
  Viewpoint viewpoint = Viewpoint::chase;
  std::vector<EyeView> eyes;
  FrameCode code;
  bool stereo = false;
  std::optional<HeadPose> head;  // as applied to the eyes
  StageTimes times;
  FrameStamps stamps;
};

struct EncodedFrame {
  std::string jpeg;
  FrameCode code;
  int width = 0, height = 0;
  bool stereo = false;
  std::optional<HeadPose> head;
  StageTimes times;
  FrameStamps stamps;
};

class FramePipeline {
 public:
  FramePipeline(GlContext& context, const VehicleModel& vehicle, const WorldModel& world,
                const PipelineSettings& settings);
  // Renders one frame of the scene seen from the viewpoint; the code carries the twin's (else the
  // aircraft's) sequence and stamp. head: the headset's pose, applied to every viewpoint but the map.
  void render(const SceneState& scene, Viewpoint viewpoint, EncodedFrame& out,
              const std::optional<HeadPose>& head = std::nullopt);
  // The GL half (on the thread the context is current on).
  void render_gl(const SceneState& scene, Viewpoint viewpoint, RenderedFrame& out,
                 const std::optional<HeadPose>& head = std::nullopt);
  // The finishing half: from one thread at a time, which need not be the GL thread. Draws into in.image.
  void finish(RenderedFrame& in, EncodedFrame& out);
  // The last frame finished, before the lens warp.
  const cv::Mat& last_image() const { return *last_image_; }
  const PipelineSettings& settings() const { return settings_; }

 private:
  void draw_hud_once(RenderedFrame& in);

  PipelineSettings settings_;
  SceneRenderer renderer_;
  std::optional<LensWarp> warp_;
  JpegEncoder encoder_;
  RenderedFrame sequential_;  // render()'s own frame
  cv::Mat warped_, hud_overlay_, hud_mask_;
  const cv::Mat* last_image_ = &sequential_.image;
};

}  // namespace vdt::render
