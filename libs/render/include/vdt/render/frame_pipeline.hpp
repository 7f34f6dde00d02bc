// One frame from a SceneState to a JPEG: views for the viewpoint (mono or stereo), the GL scene, the HUD, the
// frame code (state sequence and stamp), the optional lens pre-warp, TurboJPEG. Timings of each stage are kept
// so that the service logs them and the benchmark reports them.
#pragma once

#include <chrono>
#include <memory>
#include <optional>
#include <string>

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

struct EncodedFrame {
  std::string jpeg;
  FrameCode code;
  int width = 0, height = 0;
  bool stereo = false;
  StageTimes times;
};

class FramePipeline {
 public:
  FramePipeline(GlContext& context, const VehicleModel& vehicle, const WorldModel& world,
                const PipelineSettings& settings);
  // Renders one frame of the scene seen from the viewpoint; the code carries the twin's (else the
  // aircraft's) sequence and stamp.
  void render(const SceneState& scene, Viewpoint viewpoint, EncodedFrame& out);
  const cv::Mat& last_image() const { return image_; }
  const PipelineSettings& settings() const { return settings_; }

 private:
  PipelineSettings settings_;
  SceneRenderer renderer_;
  std::optional<LensWarp> warp_;
  JpegEncoder encoder_;
  cv::Mat image_, warped_;
};

}  // namespace vdt::render
