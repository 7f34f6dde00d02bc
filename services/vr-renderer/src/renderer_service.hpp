// The vr-renderer process's wiring: bus readers into the scene, a render thread that owns the GL context, and
// the web server that hands frames to every client through its own latest-frame slot.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "vdt/bus/filtered_reader.hpp"
#include "vdt/bus/reader.hpp"
#include "vdt/render/scene_state.hpp"
#include "vdt/runtime/service.hpp"
#include "vdt/vr_renderer/config.hpp"
#include "vdt/web/server.hpp"

namespace vdt::vr_renderer {

class RendererService {
 public:
  RendererService(runtime::ServiceContext& ctx, const RendererConfig& config);
  ~RendererService();
  std::uint16_t port() const { return server_.port(); }
  // Renders at the configured rate until the service is asked to stop (on this thread: it owns GL).
  void run();

 private:
  using Clock = std::chrono::steady_clock;
  void on_control(const web::SessionPtr& s, std::string&& text, bool binary);
  // A headset pose from a page: {"orientation": [x, y, z, w], "position": [x, y, z]}; the reason if refused.
  std::optional<std::string> take_head_pose(const web::SessionPtr& s, const nlohmann::json& head);
  // Sends one finished frame to every client (and to the save folder); on the finishing thread.
  void publish(render::EncodedFrame& frame, std::uint32_t frame_number);
  std::string status_json() const;

  runtime::ServiceContext& ctx_;
  RendererConfig config_;
  mutable std::mutex mutex_;
  render::SceneState scene_;
  Clock::time_point twin_at_{}, physical_at_{};
  render::Viewpoint viewpoint_;
  bool stereo_ = false;  // asked by a client (a WebXR session); the pipeline is rebuilt on a change
  std::uint64_t stereo_owner_ = 0;  // the session that asked; its going away restores the configured mode
  std::optional<render::HeadPose> head_;  // the headset's pose, from one page (the one that sent it last)
  std::uint64_t head_owner_ = 0;
  struct PoseBudget {
    double tokens = 0;
    Clock::time_point at{};
  };
  std::map<std::uint64_t, PoseBudget> pose_budget_;  // per session: a token bucket at max_head_pose_rate_hz
  std::uint64_t head_poses_ = 0, head_poses_refused_ = 0;
  std::condition_variable_any wake_;  // a twin state arrived (twin_arrival trigger)
  std::uint64_t arrival_frames_ = 0, timer_frames_ = 0;
  std::uint64_t other_vehicle_samples_ = 0;  // states of other vehicles that reached the callback (should stay 0)
  int saved_ = 0;
  Clock::time_point fps_window_start_{};
  std::uint64_t fps_window_frames_ = 0;
  std::string gl_summary_;
  std::uint64_t frames_ = 0, skipped_idle_ = 0;
  double last_render_ms_ = 0, last_encode_ms_ = 0, last_hud_ms_ = 0, last_warp_ms_ = 0, fps_ = 0;
  std::size_t last_jpeg_bytes_ = 0;
  int last_width_ = 0, last_height_ = 0;
  double sum_pipeline_ms_ = 0;  // render + HUD + warp + JPEG, summed over every frame
  std::shared_ptr<const std::string> latest_jpeg_;
  web::Server server_;
  // Content-filtered: only the vehicle shown is delivered (a fleet on the bus costs this process nothing).
  std::unique_ptr<bus::FilteredReader<msg::VehicleState>> twin_reader_, physical_reader_;
  std::unique_ptr<bus::FilteredReader<msg::LinkStatus>> link_reader_;
};

}  // namespace vdt::vr_renderer
