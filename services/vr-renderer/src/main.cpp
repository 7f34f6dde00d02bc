// vr-renderer: renders the twin and the aircraft (docs/VR_CONSOLE.md) with OpenGL ES 3 on EGL (a GPU device, else
// Mesa's llvmpipe), mono or stereo, with the HUD and the frame code, and serves the frames as JPEG over
// WebSocket (ws://.../ws) and MJPEG (http://.../stream.mjpg) on 127.0.0.1.
#include <iostream>

#include "renderer_service.hpp"
#include "vdt/runtime/service.hpp"

int main(int argc, char** argv) {
  vdt::vr_renderer::RendererConfig config;
  std::optional<int> port;
  bool stereo = false, lens_warp = false;
  std::optional<std::string> save_dir, viewpoint;
  std::optional<int> save_max;
  vdt::runtime::ServiceDefinition service;
  service.name = "vr-renderer";
  service.description = "vr-renderer: the twin and the aircraft in 3D, as JPEG frames over WebSocket and MJPEG";
  service.add_options = [&](CLI::App& cli) {
    cli.add_option("--port", port, "TCP port (0: the kernel chooses; overrides vr_renderer.port)")->check(CLI::Range(0, 65535));
    cli.add_flag("--stereo", stereo, "two eyes side by side (overrides vr_renderer.stereo)");
    cli.add_flag("--lens-warp", lens_warp, "pre-warp each eye for a phone-in-viewer lens");
    cli.add_option("--viewpoint", viewpoint, "chase, cockpit, ground or top");
    cli.add_option("--save-frames", save_dir, "keep a few frames as JPEG in this folder (renders even unwatched)");
    cli.add_option("--save-max", save_max, "how many frames --save-frames keeps (default 10)")->check(CLI::Range(1, 100000));
  };
  service.configure = [&](const vdt::config::Node& root) {
    config = vdt::vr_renderer::read_config(root);
    if (port) config.port = static_cast<std::uint16_t>(*port);
    if (stereo) config.pipeline.stereo = true;
    if (lens_warp) config.pipeline.lens_warp = true;
    if (viewpoint) {
      const auto v = vdt::render::viewpoint_from(*viewpoint);
      if (!v) throw std::invalid_argument("--viewpoint: chase, cockpit, ground or top, not '" + *viewpoint + "'");
      config.viewpoint = *v;
    }
    if (save_dir) config.save_dir = *save_dir;
    if (save_max) config.save_max = *save_max;
  };
  service.run = [&](vdt::runtime::ServiceContext& ctx) {
    vdt::vr_renderer::RendererService renderer(ctx, config);
    std::cout << "vr-renderer: http://" << config.bind_address << ":" << renderer.port() << "/ (ws /ws, mjpeg /stream.mjpg)"
              << std::endl;
    ctx.set_health(vdt::msg::SERVICE_STATE_RUNNING, "");
    renderer.run();
    return 0;
  };
  return vdt::runtime::run_service(argc, argv, service);
}
