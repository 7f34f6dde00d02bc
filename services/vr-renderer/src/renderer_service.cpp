#include "renderer_service.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

#include "frame_header.hpp"
#include "vdt/geometry/geometry.hpp"
#include "vdt/msg/reflect.hpp"
#include "vdt/runtime/health.hpp"

namespace vdt::vr_renderer {
namespace {

std::string short_name(std::string_view e, std::string_view prefix) {
  if (e.substr(0, prefix.size()) == prefix) e.remove_prefix(prefix.size());
  return std::string(e);
}

render::VehicleSnapshot snapshot_of(const msg::VehicleState& s) {
  render::VehicleSnapshot v;
  v.valid = true;
  v.stamp_ns = s.stamp_ns();
  v.sequence = s.sequence_number();
  v.position_ned_m = {s.position_ned_m().x(), s.position_ned_m().y(), s.position_ned_m().z()};
  v.velocity_ned_mps = {s.velocity_ned_mps().x(), s.velocity_ned_mps().y(), s.velocity_ned_mps().z()};
  v.attitude = Eigen::Quaterniond(s.attitude().w(), s.attitude().x(), s.attitude().y(), s.attitude().z());
  if (!v.attitude.coeffs().allFinite() || v.attitude.norm() < 1e-6) v.attitude = Eigen::Quaterniond::Identity();
  v.front_tilt_rad = std::isfinite(s.front_tilt_rad()) ? s.front_tilt_rad() : std::numbers::pi / 2;
  for (std::size_t i = 0; i < 4; ++i) v.rotor_throttle[i] = s.actuators().rotor_throttle()[i];
  v.airspeed_mps = s.airspeed_mps();
  v.flight_mode = short_name(msg::reflect::enum_name(s.flight_mode()), "FLIGHT_MODE_");
  v.vtol_phase = short_name(msg::reflect::enum_name(s.vtol_phase()), "VTOL_PHASE_");
  v.armed = s.armed();
  v.battery_soc = s.battery().state_of_charge();
  v.battery_voltage_v = s.battery().voltage_v();
  return v;
}

std::int64_t wall_ns() { return runtime::wall_clock_ns(); }

}  // namespace

RendererService::RendererService(runtime::ServiceContext& ctx, const RendererConfig& config)
    : ctx_(ctx), config_(config), viewpoint_(config.viewpoint), stereo_(config.pipeline.stereo),
      server_(config.bind_address, config.port) {
  scene_.route_ned_m = config_.route_ned_m;
  scene_.stale_after_s = config_.stale_after_s;
  const auto vehicle = config_.vehicle_id;
  const auto on_state = [this, vehicle](bool twin) {
    return [this, vehicle, twin](const msg::VehicleState& s, const bus::SampleMeta& m) {
      if (!m.valid_data || vehicle != s.vehicle_id().c_str()) return;
      auto snap = snapshot_of(s);
      std::lock_guard lock(mutex_);
      (twin ? scene_.twin_trail : scene_.physical_trail).add(snap.position_ned_m);
      (twin ? scene_.twin : scene_.physical) = std::move(snap);
      (twin ? twin_at_ : physical_at_) = Clock::now();
    };
  };
  twin_reader_ = std::make_unique<bus::Reader<msg::VehicleState>>(ctx.bus(), bus::topics::twin_state, on_state(true));
  physical_reader_ = std::make_unique<bus::Reader<msg::VehicleState>>(ctx.bus(), bus::topics::physical_state, on_state(false));
  link_reader_ = std::make_unique<bus::Reader<msg::LinkStatus>>(
      ctx.bus(), bus::topics::link_status, [this, vehicle](const msg::LinkStatus& l, const bus::SampleMeta& m) {
        if (!m.valid_data || vehicle != l.vehicle_id().c_str()) return;
        std::lock_guard lock(mutex_);
        auto& k = scene_.link;
        k.valid = true;
        k.link_up = l.link_up();
        k.engagement = short_name(msg::reflect::enum_name(l.engagement()), "ENGAGEMENT_");
        k.round_trip_time_s = l.round_trip_time_s();
        k.loss_ratio = l.telemetry_loss_ratio();
        k.setpoint_rate_hz = l.setpoint_rate_hz();
        k.sync_position_error_m = l.sync_position_error_m();
      });

  web::WebSocketHandlers ws;
  ws.max_message_bytes = 1024;
  ws.on_message = [this](const web::SessionPtr& s, std::string&& t, bool b) { on_control(s, std::move(t), b); };
  ws.on_close = [this](const web::SessionPtr& s) {
    std::lock_guard lock(mutex_);
    if (stereo_owner_ == s->id()) {  // a headset page that went away without asking for mono again
      stereo_ = config_.pipeline.stereo;
      stereo_owner_ = 0;
    }
  };
  server_.websocket("/ws", std::move(ws));
  server_.mjpeg("/stream.mjpg");
  server_.origin_policy(web::OriginPolicy::loopback);
  server_.handle("/status.json", [this](const web::Request&) { return web::Response::json(status_json()); });
  server_.handle("/frame.jpg", [this](const web::Request&) {
    std::shared_ptr<const std::string> j;
    {
      std::lock_guard lock(mutex_);
      j = latest_jpeg_;
    }
    if (!j) return web::Response::text(503, "no frame rendered yet (frames are rendered while someone watches)\n");
    web::Response r;
    r.content_type = "image/jpeg";
    r.body = *j;
    return r;
  });
  server_.handle("/", [](const web::Request&) {
    web::Response r;
    r.content_type = "text/html; charset=utf-8";
    r.body = "<!doctype html><title>vr-renderer</title><body style='margin:0;background:#000'>"
             "<img src='/stream.mjpg' style='width:100%'></body>";
    return r;
  });
  server_.start();
}

RendererService::~RendererService() { server_.stop(); }

void RendererService::on_control(const web::SessionPtr& s, std::string&& text, bool binary) {
  const auto refuse = [&](const std::string& why) {
    s->send_text(nlohmann::json({{"type", "refused"}, {"reason", why}}).dump());
  };
  if (binary) return refuse("binary messages are not accepted");
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return refuse("not a JSON object");
  for (const auto& [k, v] : j.items())
    if (k != "view" && k != "stereo") return refuse("unknown field '" + k + "' (view, stereo)");
  std::optional<render::Viewpoint> vp;
  if (const auto it = j.find("view"); it != j.end()) {
    if (!it->is_string()) return refuse("field 'view' must be a string");
    vp = render::viewpoint_from(it->get<std::string>());
    if (!vp) return refuse("unknown view '" + it->get<std::string>().substr(0, 32) + "' (chase, cockpit, ground, top)");
  }
  std::optional<bool> stereo;
  if (const auto it = j.find("stereo"); it != j.end()) {
    if (!it->is_boolean()) return refuse("field 'stereo' must be true or false");
    stereo = it->get<bool>();
  }
  if (!vp && !stereo) return refuse("nothing asked: send view and/or stereo");
  std::lock_guard lock(mutex_);
  if (vp) viewpoint_ = *vp;
  if (stereo) {
    stereo_ = *stereo;
    stereo_owner_ = s->id();
  }
}

std::string RendererService::status_json() const {
  std::lock_guard lock(mutex_);
  return nlohmann::json({{"gl", gl_summary_},
                         {"frames", frames_},
                         {"fps", fps_},
                         {"viewpoint", render::to_string(viewpoint_)},
                         {"stereo", stereo_},
                         {"width", last_width_},
                         {"height", last_height_},
                         {"render_ms", last_render_ms_},
                         {"hud_ms", last_hud_ms_},
                         {"warp_ms", last_warp_ms_},
                         {"encode_ms", last_encode_ms_},
                         {"jpeg_bytes", last_jpeg_bytes_},
                         {"mean_pipeline_ms", frames_ ? sum_pipeline_ms_ / static_cast<double>(frames_) : 0.0},
                         {"websocket_clients", server_.websocket_clients("/ws")},
                         {"mjpeg_clients", server_.mjpeg_clients()}})
      .dump();
}

void RendererService::run() {
  // GL lives on this thread only: context, scene and pipeline are made here.
  render::GlContext gl(config_.egl_platform);
  const auto& info = gl.info();
  {
    std::lock_guard lock(mutex_);
    gl_summary_ = info.platform + ": " + info.renderer + " (" + info.version + ")";
  }
  ctx_.log().info("vr.gl", {{"platform", info.platform}, {"renderer", info.renderer}, {"version", info.version},
                            {"device", info.device}, {"software", info.software}});
  const auto geometry_file = config_.geometry_file.empty()
                                 ? std::filesystem::path(VDT_SOURCE_CONFIG_DIR) / "vehicles/kp2-geometry.yaml"
                                 : config_.geometry_file;
  const auto geometry = geometry::Geometry::load_file(geometry_file);
  const auto vehicle = render::build_vehicle_model(geometry);
  const auto world = render::build_world_model(config_.world);
  auto settings = config_.pipeline;
  auto pipeline = std::make_unique<render::FramePipeline>(gl, vehicle, world, settings);
  ctx_.log().info("vr.scene", {{"geometry", geometry_file.string()}, {"airframe_triangles", vehicle.airframe.triangle_count()},
                               {"world_triangles", world.solid.triangle_count()},
                               {"frame", std::to_string(settings.frame_width()) + "x" + std::to_string(settings.frame_height())},
                               {"stereo", settings.stereo}});
  if (!config_.save_dir.empty()) std::filesystem::create_directories(config_.save_dir);

  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / config_.rate_hz));
  auto next = Clock::now();
  auto last = Clock::now();
  int saved = 0;
  render::EncodedFrame frame;
  std::uint32_t frame_number = 0;
  double fps_window_start = 0;
  std::uint64_t fps_window_frames = 0;
  const auto t0 = Clock::now();
  while (!ctx_.stop().stop_requested()) {
    ctx_.stop().wait_for(next - Clock::now());
    if (ctx_.stop().stop_requested()) break;
    next += period;
    const auto now = Clock::now();
    if (next < now) next = now + period;  // behind: drop the frames we could not make, never burst
    const bool saving = !config_.save_dir.empty() && saved < config_.save_max;
    const bool watched = server_.websocket_clients("/ws") + server_.mjpeg_clients() > 0;
    if (!watched && !saving && !config_.render_without_clients) {
      std::lock_guard lock(mutex_);
      ++skipped_idle_;
      continue;
    }
    render::SceneState scene;
    render::Viewpoint viewpoint;
    bool stereo = false;
    {
      std::lock_guard lock(mutex_);
      scene_.twin_age_s = scene_.twin.valid ? std::chrono::duration<double>(now - twin_at_).count() : 1e9;
      scene_.physical_age_s = scene_.physical.valid ? std::chrono::duration<double>(now - physical_at_).count() : 1e9;
      // Blades turn at a visible 1.5 revolutions per second at full throttle (the real rate would alias).
      const double dt = std::chrono::duration<double>(now - last).count();
      const auto& v = scene_.twin.valid ? scene_.twin : scene_.physical;
      for (std::size_t i = 0; i < 4 && i < vehicle.rotors.size(); ++i)
        scene_.rotor_phase_rad[i] = std::fmod(
            scene_.rotor_phase_rad[i] + vehicle.rotors[i].spin * v.rotor_throttle[i] * 2 * std::numbers::pi * 1.5 * dt,
            2 * std::numbers::pi);
      scene = scene_;
      viewpoint = viewpoint_;
      stereo = stereo_;
    }
    last = now;
    if (stereo != settings.stereo) {  // a client switched mono/stereo: a framebuffer of the other size
      settings.stereo = stereo;
      pipeline = std::make_unique<render::FramePipeline>(gl, vehicle, world, settings);
      ctx_.log().info("vr.mode", {{"stereo", stereo},
                                  {"frame", std::to_string(settings.frame_width()) + "x" + std::to_string(settings.frame_height())}});
    }
    pipeline->render(scene, viewpoint, frame);
    ++frame_number;
    FrameHeader h;
    h.frame = frame_number;
    h.state_sequence = frame.code.sequence;
    h.state_stamp_ns = frame.code.stamp_us * 1000;
    h.sent_ns = wall_ns();
    h.width = static_cast<std::uint16_t>(frame.width);
    h.height = static_cast<std::uint16_t>(frame.height);
    h.stereo = frame.stereo;
    auto message = std::make_shared<std::string>();
    message->reserve(kFrameHeaderBytes + frame.jpeg.size());
    append_header(*message, h);
    message->append(frame.jpeg);
    server_.broadcast_latest("/ws", message);
    server_.publish_mjpeg(frame.jpeg, {{"X-Timestamp", std::to_string(h.state_stamp_ns)},
                                       {"X-Sequence", std::to_string(h.state_sequence)},
                                       {"X-Frame", std::to_string(h.frame)}});
    auto jpeg = std::make_shared<const std::string>(frame.jpeg);
    if (saving && frame_number % static_cast<std::uint32_t>(config_.save_every) == 1 % config_.save_every) {
      char name[64];
      std::snprintf(name, sizeof name, "frame_%06u.jpg", frame_number);
      std::ofstream(config_.save_dir / name, std::ios::binary) << *jpeg;
      ++saved;
    }
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    std::lock_guard lock(mutex_);
    latest_jpeg_ = std::move(jpeg);
    ++frames_;
    ++fps_window_frames;
    if (t - fps_window_start >= 2.0) {
      fps_ = fps_window_frames / (t - fps_window_start);
      fps_window_start = t;
      fps_window_frames = 0;
    }
    last_render_ms_ = frame.times.render_ms;
    last_hud_ms_ = frame.times.hud_ms;
    last_warp_ms_ = frame.times.warp_ms;
    last_encode_ms_ = frame.times.encode_ms;
    last_jpeg_bytes_ = frame.jpeg.size();
    last_width_ = frame.width;
    last_height_ = frame.height;
    sum_pipeline_ms_ += frame.times.render_ms + frame.times.hud_ms + frame.times.warp_ms + frame.times.encode_ms;
  }
  ctx_.log().info("vr.stopped", {{"frames", frames_}, {"idle_ticks", skipped_idle_}});
}

}  // namespace vdt::vr_renderer
