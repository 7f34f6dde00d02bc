#include "vdt/render/frame_pipeline.hpp"

#include <opencv2/core.hpp>

#include "vdt/render/hud.hpp"

namespace vdt::render {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

}  // namespace

std::int64_t wall_clock_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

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

void FramePipeline::render(const SceneState& scene, Viewpoint viewpoint, EncodedFrame& out,
                           const std::optional<HeadPose>& head) {
  render_gl(scene, viewpoint, sequential_, head);
  finish(sequential_, out);
}

void FramePipeline::render_gl(const SceneState& scene, Viewpoint viewpoint, RenderedFrame& out,
                              const std::optional<HeadPose>& head) {
  out.stamps = {};
  out.stamps.picked_ns = wall_clock_now_ns();
  const auto& subject = scene.twin.valid ? scene.twin : scene.physical;
  CameraPose pose = camera_pose(viewpoint, subject, settings_.view);
  out.head.reset();
  if (head && follows_head(viewpoint)) {
    pose = apply_head_pose(pose, *head);
    out.head = head;
  }
  out.eyes.clear();
  if (settings_.stereo)
    out.eyes = stereo_views(pose, settings_.view, settings_.stereo_settings, settings_.eye_width, settings_.eye_height);
  else
    out.eyes.push_back(mono_view(pose, settings_.view, settings_.width, settings_.height));

  const auto t = Clock::now();
  renderer_.render(scene, out.eyes, out.image);
  out.times = {};
  out.times.render_ms = ms_since(t);
  out.stamps.rendered_ns = wall_clock_now_ns();
  out.scene = scene;
  out.viewpoint = viewpoint;
  out.stereo = settings_.stereo;
  out.code = {subject.valid ? subject.sequence : 0u, subject.valid ? subject.stamp_ns / 1000 : 0};
}

void FramePipeline::draw_hud_once(RenderedFrame& in) {
  // The same picture goes on every eye: draw it once on a transparent overlay, copy its drawn pixels onto each.
  const cv::Size eye(in.eyes.front().width, in.eyes.front().height);
  hud_overlay_.create(eye, CV_8UC4);
  hud_overlay_.setTo(cv::Scalar::all(0));
  draw_hud(hud_overlay_, cv::Rect(0, 0, eye.width, eye.height), in.scene, in.viewpoint);
  cv::extractChannel(hud_overlay_, hud_mask_, 3);  // every HUD colour is opaque
  for (const auto& e : in.eyes) hud_overlay_.copyTo(in.image(cv::Rect(e.x, e.y, e.width, e.height)), hud_mask_);
}

void FramePipeline::finish(RenderedFrame& in, EncodedFrame& out) {
  out.times = in.times;
  out.stamps = in.stamps;
  out.head = in.head;
  auto t = Clock::now();
  if (settings_.hud) {
    if (settings_.shared_hud && in.eyes.size() > 1)
      draw_hud_once(in);
    else
      for (const auto& e : in.eyes) draw_hud(in.image, cv::Rect(e.x, e.y, e.width, e.height), in.scene, in.viewpoint);
  }
  out.times.hud_ms = ms_since(t);
  last_image_ = &in.image;

  cv::Mat* final_image = &in.image;
  t = Clock::now();
  if (warp_) {
    warp_->apply(in.image, warped_);
    final_image = &warped_;
  }
  out.times.warp_ms = ms_since(t);

  // The code goes in after the warp, so that it stays readable (and square) in the frame that is sent.
  out.code = in.code;
  draw_frame_code(*final_image, out.code);

  t = Clock::now();
  out.jpeg.clear();
  encoder_.encode(*final_image, out.jpeg);
  out.times.encode_ms = ms_since(t);
  out.stamps.encoded_ns = wall_clock_now_ns();
  out.width = final_image->cols;
  out.height = final_image->rows;
  out.stereo = in.stereo;
}

}  // namespace vdt::render
