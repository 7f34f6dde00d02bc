// Frames per second and CPU per frame of the whole frame pipeline (scene, HUD, frame code, JPEG) on this
// machine's GL (llvmpipe without a GPU), for mono 1280x720, stereo 2x960x1080 and 2x480x540. Each case runs, in
// the same process one after the other:
//   clear+read  the floor of any frame: clear the framebuffer and read it back, nothing drawn;
//   sequential  the old pipeline, the baseline: render, read back, HUD drawn on each eye, JPEG, one thread;
//   seq+shared  the same with the HUD drawn once and copied onto both eyes;
//   overlapped  the HUD drawn once, frame k+1 drawn on the GL thread while frame k is finished (HUD, JPEG) on a
//               second thread (OverlappedPipeline).
// CPU is the process's CPU time (llvmpipe's threads included) per frame. The load average is printed before and
// after: on 2 cores other work halves the wall-clock figures.
// The designs take turns for --rounds rounds of --frames frames each (figures are the mean over the rounds).
//   build/bench/bench_render [--frames N] [--rounds 3] [--lens-warp] [--case mono|stereo|small]
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <string>

#include "load_average.hpp"
#include "vdt/render/frame_pipeline.hpp"
#include "vdt/render/overlapped_pipeline.hpp"
#include "vdt/render/world_model.hpp"

using namespace vdt::render;

namespace {

double cpu_s() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + t.tv_nsec * 1e-9;
}

double wall_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

using vdt::bench::load_average;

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
  double wall_ms = 0, cpu_ms = 0;
};

struct Stages {
  StageTimes sum;
  double bytes = 0;
  int n = 0;
  void add(const EncodedFrame& f) {
    sum.render_ms += f.times.render_ms;
    sum.hud_ms += f.times.hud_ms;
    sum.warp_ms += f.times.warp_ms;
    sum.encode_ms += f.times.encode_ms;
    bytes += static_cast<double>(f.jpeg.size());
    ++n;
  }
};

// Runs `frames` frames after a warm-up (JIT of the shaders, first allocations); `after` waits for the last one.
template <class F, class G>
Figure measure(int frames, F&& one, G&& after) {
  for (int i = 0; i < 5; ++i) one(i);
  after();
  const double w0 = wall_s(), c0 = cpu_s();
  for (int i = 0; i < frames; ++i) one(i);
  after();
  return {(wall_s() - w0) * 1e3 / frames, (cpu_s() - c0) * 1e3 / frames};
}

void row(const char* name, const Figure& f, const Stages* s, const Figure& baseline, const char* ratio_note) {
  std::printf("  %-12s %7.1f fps %8.2f ms %8.2f ms CPU", name, 1e3 / f.wall_ms, f.wall_ms, f.cpu_ms);
  if (s && s->n)
    std::printf(" | render %6.2f hud %5.2f warp %5.2f jpeg %5.2f | %6.1f KB", s->sum.render_ms / s->n, s->sum.hud_ms / s->n,
                s->sum.warp_ms / s->n, s->sum.encode_ms / s->n, s->bytes / s->n / 1024);
  else
    std::printf(" | %-52s |", "");
  std::printf(" | %5.2fx fps %s\n", baseline.wall_ms / f.wall_ms, ratio_note);
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 60, rounds = 3;
  bool lens = false;
  std::string only;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::stoi(argv[++i]);
    else if (!std::strcmp(argv[i], "--lens-warp")) lens = true;
    else if (!std::strcmp(argv[i], "--case") && i + 1 < argc) only = argv[++i];
    else if (!std::strcmp(argv[i], "--rounds") && i + 1 < argc) rounds = std::max(1, std::stoi(argv[++i]));
    else {
      std::fprintf(stderr, "usage: bench_render [--frames N] [--rounds N] [--lens-warp] [--case mono|stereo|small]\n");
      return 64;
    }
  }
  GlContext gl(EglPlatform::automatic);
  std::printf("EGL platform %s, GL_RENDERER %s, %s\n", gl.info().platform.c_str(), gl.info().renderer.c_str(),
              gl.info().version.c_str());
  const auto g = vdt::geometry::Geometry::load_file(std::string(VDT_SOURCE_DIR) + "/config/vehicles/kp2-geometry.yaml");
  const auto vehicle = build_vehicle_model(g);
  const auto world = build_world_model(default_world());
  std::printf("scene: %zu airframe + %zu world triangles; %d rounds of %d frames per design; load average %s (1/5/15 min)\n\n",
              vehicle.airframe.triangle_count(), world.solid.triangle_count(), rounds, frames, load_average().c_str());
  struct Case {
    const char* key;
    const char* name;
    bool stereo;
    int w, h;
    double target_fps;
  };
  for (const Case c : {Case{"mono", "mono 1280x720", false, 1280, 720, 0}, Case{"stereo", "stereo 2x960x1080", true, 960, 1080, 30},
                       Case{"small", "stereo 2x480x540", true, 480, 540, 72}}) {
    if (!only.empty() && only != c.key) continue;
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
    std::printf("%s%s (load %s)%s\n", c.name, ps.lens_warp ? " +warp" : "", load_average().c_str(),
                c.target_fps > 0 ? (" target " + std::to_string(static_cast<int>(c.target_fps)) + " fps").c_str() : "");
    const auto none = [] {};

    SceneRenderer bare(gl, vehicle, world, ps.frame_width(), ps.frame_height());
    PipelineSettings old = ps;
    old.shared_hud = false;
    FramePipeline sequential(gl, vehicle, world, old);
    FramePipeline shared(gl, vehicle, world, ps);
    FramePipeline overlapped_pipeline(gl, vehicle, world, ps);
    cv::Mat img;
    EncodedFrame f;
    Stages s_seq, s_shared, s_over;
    Figure floor, seq, seq_shared, over;
    double waited = 0;
    const auto add = [&](Figure& total, const Figure& one) {
      total.wall_ms += one.wall_ms / rounds;
      total.cpu_ms += one.cpu_ms / rounds;
    };
    // The designs take turns, round after round, so that a change in the machine's load falls on all of them.
    for (int r = 0; r < rounds; ++r) {
      add(floor, measure(frames, [&](int) { bare.clear_and_read(img); }, none));
      add(seq, measure(frames, [&](int i) { sequential.render(scene_at(i), Viewpoint::chase, f); s_seq.add(f); }, none));
      add(seq_shared, measure(frames, [&](int i) { shared.render(scene_at(i), Viewpoint::chase, f); s_shared.add(f); }, none));
      OverlappedPipeline overlapped(overlapped_pipeline, [&](EncodedFrame& e) { s_over.add(e); });
      add(over, measure(frames, [&](int i) { overlapped.submit(scene_at(i), Viewpoint::chase); }, [&] { overlapped.drain(); }));
      waited += overlapped.waited_ms() / (frames + 5) / rounds;
    }
    row("clear+read", floor, nullptr, seq, "(floor)");
    row("sequential", seq, &s_seq, seq, "(baseline: the old pipeline)");
    row("seq+shared", seq_shared, &s_shared, seq, "");
    char note[96];
    std::snprintf(note, sizeof note, "(GL thread waited %.2f ms/frame for the finishing thread)", waited);
    row("overlapped", over, &s_over, seq, note);
    if (c.target_fps > 0)
      std::printf("  target %.0f fps: %s by the overlapped pipeline (%.1f fps) at load %s\n\n", c.target_fps,
                  1e3 / over.wall_ms >= c.target_fps ? "MET" : "NOT met", 1e3 / over.wall_ms, load_average().c_str());
    else
      std::printf("\n");
  }
  std::printf("fps = 1000 / wall ms per frame; ratio = fps against the sequential baseline of the same size. Stage columns "
              "are wall ms per frame (in the overlapped run render and finishing overlap, so they add up to more than the "
              "frame time).\n");
  return 0;
}
