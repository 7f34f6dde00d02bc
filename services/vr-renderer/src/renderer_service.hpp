// The vr-renderer process's wiring: bus readers into the scene, a render thread that owns the GL context, and
// the web server that hands frames to every client through its own latest-frame slot.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>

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
  std::string status_json() const;

  runtime::ServiceContext& ctx_;
  RendererConfig config_;
  mutable std::mutex mutex_;
  render::SceneState scene_;
  Clock::time_point twin_at_{}, physical_at_{};
  render::Viewpoint viewpoint_;
  bool stereo_ = false;  // asked by a client (a WebXR session); the pipeline is rebuilt on a change
  std::uint64_t stereo_owner_ = 0;  // the session that asked; its going away restores the configured mode
  std::string gl_summary_;
  std::uint64_t frames_ = 0, skipped_idle_ = 0;
  double last_render_ms_ = 0, last_encode_ms_ = 0, last_hud_ms_ = 0, last_warp_ms_ = 0, fps_ = 0;
  std::size_t last_jpeg_bytes_ = 0;
  int last_width_ = 0, last_height_ = 0;
  double sum_pipeline_ms_ = 0;  // render + HUD + warp + JPEG, summed over every frame
  std::shared_ptr<const std::string> latest_jpeg_;
  web::Server server_;
  std::unique_ptr<bus::Reader<msg::VehicleState>> twin_reader_, physical_reader_;
  std::unique_ptr<bus::Reader<msg::LinkStatus>> link_reader_;
};

}  // namespace vdt::vr_renderer
