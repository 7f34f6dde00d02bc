// The vr-renderer's configuration (config/vr-renderer.yaml, section vr_renderer). Every value is checked; a
// bad one stops the start with file, line, key and reason. Angles are degrees in the file, radians here.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vdt/config/config.hpp"
#include "vdt/render/frame_pipeline.hpp"
#include "vdt/render/gl_context.hpp"
#include "vdt/render/world_model.hpp"

namespace vdt::vr_renderer {

struct RendererConfig {
  std::string vehicle_id = "kp2-1";
  std::filesystem::path geometry_file;  // empty: the source tree's config/vehicles/kp2-geometry.yaml
  render::EglPlatform egl_platform = render::EglPlatform::automatic;
  double rate_hz = 30.0;
  // When a frame is drawn: twin_arrival (the first twin state that arrives once a frame falls due on the rate's
  // grid starts it at once, so the state is fresh when drawn; at due + arrival_grace_s without one, the timer
  // draws it) or timer (on the grid, with whatever state is newest).
  bool trigger_on_twin_arrival = true;
  double arrival_grace_s = 0.015;
  // Stereo: frame k+1 drawn on the GL thread while frame k gets its HUD and JPEG on a second thread.
  bool overlap_stages = true;
  // The most headset poses a page may send per second (WebXR frames come at 60-120 Hz).
  double max_head_pose_rate_hz = 150.0;
  render::Viewpoint viewpoint = render::Viewpoint::chase;
  render::PipelineSettings pipeline;
  render::WorldSpec world = render::default_world();
  std::vector<Eigen::Vector3d> route_ned_m;  // drawn as a closed loop (the square)
  double stale_after_s = 0.5;
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 8090;
  bool allow_remote = false;
  bool render_without_clients = false;  // false: idle (no GL work) while nobody watches and nothing is saved
  std::filesystem::path save_dir;       // non-empty: keep every save_every-th frame as JPEG, at most save_max
  int save_every = 30;
  int save_max = 10;
};

RendererConfig read_config(const config::Node& root);

}  // namespace vdt::vr_renderer
