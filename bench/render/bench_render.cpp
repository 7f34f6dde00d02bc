// Frames per second and CPU per frame of the whole frame pipeline (scene, HUD, frame code, JPEG) on this
// machine's GL (llvmpipe without a GPU), for mono 1280x720, stereo 2x960x1080 and 2x480x540, each beside a bare
// clear-and-read-back of the same framebuffer measured in the same run (the floor of any frame: GL to memory).
// CPU is the process's CPU time (llvmpipe's threads included) per frame.
//   build/bench/bench_render [--frames N] [--lens-warp]
#include <time.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include "vdt/render/frame_pipeline.hpp"
#include "vdt/render/world_model.hpp"

using namespace vdt::render;

namespace {

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

SceneState scene_at(int i) {
  SceneState s;
  s.twin.valid = true;
  s.twin.sequence = static_cast<std::uint32_t>(i);
  s.twin.stamp_ns = static_cast<std::int64_t>(wall_s() * 1e9);
  const double t = i * 0.033;
  s.twin.position_ned_m = {10 * std::sin(0.2 * t), 10 * std::cos(0.2 * t), -12};
  s.twin.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.2 * t, Eigen::Vector3d::UnitZ()));
  s.twin.front_tilt_rad = 1.0;
  s.twin.rotor_throttle = {0.6, 0.6, 0.6, 0.6};
  s.twin.battery_soc = 0.8;
  s.physical = s.twin;
  s.physical.position_ned_m.x() += 1.0;
  for (int k = 0; k < 300; ++k) s.twin_trail.add({10 * std::sin(0.01 * k), 10 * std::cos(0.01 * k), -12});
  s.physical_trail = s.twin_trail;
  s.route_ned_m = {{0, 0, -10}, {20, 0, -10}, {20, 20, -10}, {0, 20, -10}};
  s.twin_age_s = s.physical_age_s = 0.01;
  s.link.valid = true;
  s.link.link_up = true;
  return s;
}

struct Figure {
  double wall_ms, cpu_ms;
};

template <class F>
Figure measure(int frames, F&& one) {
  for (int i = 0; i < 5; ++i) one(i);  // warm-up: JIT of the shaders, first allocations
  const double w0 = wall_s(), c0 = cpu_s();
  for (int i = 0; i < frames; ++i) one(i);
  return {(wall_s() - w0) * 1e3 / frames, (cpu_s() - c0) * 1e3 / frames};
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60;
  bool lens = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--lens-warp")) lens = true;
    else {
      std::fprintf(stderr, "usage: bench_render [--frames N] [--lens-warp]\n");
      return 64;
    }
  }
  GlContext gl(EglPlatform::automatic);
  std::printf("EGL platform %s, GL_RENDERER %s, %s\n", gl.info().platform.c_str(), gl.info().renderer.c_str(),
              gl.info().version.c_str());
  const auto g = vdt::geometry::Geometry::load_file(std::string(VDT_SOURCE_DIR) + "/config/vehicles/kp2-geometry.yaml");
  const auto vehicle = build_vehicle_model(g);
  const auto world = build_world_model(default_world());
  std::printf("scene: %zu airframe + %zu world triangles; %d frames per case\n\n", vehicle.airframe.triangle_count(),
              world.solid.triangle_count(), frames);
  std::printf("%-26s %9s %9s %9s | %-9s %9s %9s | %7s %7s %7s %7s | %8s %9s\n", "case", "fps", "wall ms", "CPU ms",
              "baseline", "wall ms", "CPU ms", "render", "hud", "warp", "jpeg", "KB/frame", "ratio");
  struct Case {
    const char* name;
    bool stereo;
    int w, h;
  };
  for (const Case c : {Case{"mono 1280x720", false, 1280, 720}, Case{"stereo 2x960x1080", true, 960, 1080},
                       Case{"stereo 2x480x540", true, 480, 540}}) {
    PipelineSettings ps;
    ps.stereo = c.stereo;
    if (c.stereo) {
      ps.eye_width = c.w;
      ps.eye_height = c.h;
    } else {
      ps.width = c.w;
      ps.height = c.h;
    }
    ps.lens_warp = lens && c.stereo;
    FramePipeline pipeline(gl, vehicle, world, ps);
    EncodedFrame f;
    StageTimes sum;
    double bytes = 0;
    int n = 0;
    const Figure full = measure(frames, [&](int i) {
      pipeline.render(scene_at(i), Viewpoint::chase, f);
      sum.render_ms += f.times.render_ms;
      sum.hud_ms += f.times.hud_ms;
      sum.warp_ms += f.times.warp_ms;
      sum.encode_ms += f.times.encode_ms;
      bytes += static_cast<double>(f.jpeg.size());
      ++n;
    });
    SceneRenderer bare(gl, vehicle, world, ps.frame_width(), ps.frame_height());
    cv::Mat img;
    const Figure base = measure(frames, [&](int) { bare.clear_and_read(img); });
    std::printf("%-26s %9.1f %9.2f %9.2f | %-9s %9.2f %9.2f | %7.2f %7.2f %7.2f %7.2f | %8.1f %8.1fx\n",
                (std::string(c.name) + (ps.lens_warp ? " +warp" : "")).c_str(), 1e3 / full.wall_ms, full.wall_ms,
                full.cpu_ms, "clear+read", base.wall_ms, base.cpu_ms, sum.render_ms / n, sum.hud_ms / n, sum.warp_ms / n,
                sum.encode_ms / n, bytes / n / 1024, full.wall_ms / base.wall_ms);
  }
  std::printf("\nfps = 1000 / wall ms of the whole pipeline; ratio = wall ms against the bare clear-and-read-back of the "
              "same size. Stage columns are wall ms per frame.\n");
  return 0;
}
