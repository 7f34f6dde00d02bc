#include "vdt/render/frame_pipeline.hpp"

#include "vdt/render/hud.hpp"

namespace vdt::render {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

FramePipeline::FramePipeline(GlContext& context, const VehicleModel& vehicle, const WorldModel& world,
                             const PipelineSettings& settings)
    : settings_(settings),
      renderer_(context, vehicle, world, settings.frame_width(), settings.frame_height()),
      encoder_(settings.jpeg_quality) {
  if (settings.lens_warp) {
    const cv::Size eye = settings.stereo ? cv::Size(settings.eye_width, settings.eye_height)
                                         : cv::Size(settings.width, settings.height);
    warp_.emplace(eye, settings.stereo ? 2 : 1, settings.lens);
  }
}

void FramePipeline::render(const SceneState& scene, Viewpoint viewpoint, EncodedFrame& out) {
  using Clock = std::chrono::steady_clock;
  const auto& subject = scene.twin.valid ? scene.twin : scene.physical;
  const CameraPose pose = camera_pose(viewpoint, subject, settings_.view);
  std::vector<EyeView> eyes;
  if (settings_.stereo)
    eyes = stereo_views(pose, settings_.view, settings_.stereo_settings, settings_.eye_width, settings_.eye_height);
  else
    eyes.push_back(mono_view(pose, settings_.view, settings_.width, settings_.height));

  auto t = Clock::now();
  renderer_.render(scene, eyes, image_);
  out.times.render_ms = ms_since(t);

  t = Clock::now();
  if (settings_.hud)
    for (const auto& e : eyes) draw_hud(image_, cv::Rect(e.x, e.y, e.width, e.height), scene, viewpoint);
  out.times.hud_ms = ms_since(t);

  const cv::Mat* final_image = &image_;
  t = Clock::now();
  if (warp_) {
    warp_->apply(image_, warped_);
    final_image = &warped_;
  }
  out.times.warp_ms = ms_since(t);

  // The code goes in after the warp, so that it stays readable (and square) in the frame that is sent.
  out.code = {subject.valid ? subject.sequence : 0u, subject.valid ? subject.stamp_ns / 1000 : 0};
  cv::Mat& coded = const_cast<cv::Mat&>(*final_image);
  draw_frame_code(coded, out.code);

  t = Clock::now();
  out.jpeg.clear();
  encoder_.encode(*final_image, out.jpeg);
  out.times.encode_ms = ms_since(t);
  out.width = final_image->cols;
  out.height = final_image->rows;
  out.stereo = settings_.stereo;
}

}  // namespace vdt::render
