#include "renderer_service.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>

#include "frame_header.hpp"
#include "vdt/render/overlapped_pipeline.hpp"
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
      if (!m.valid_data) return;
      if (vehicle != s.vehicle_id().c_str()) {  // the filtered topic should never let one through
        std::lock_guard lock(mutex_);
        ++other_vehicle_samples_;
        return;
      }
      auto snap = snapshot_of(s);
      {
        std::lock_guard lock(mutex_);
        (twin ? scene_.twin_trail : scene_.physical_trail).add(snap.position_ned_m);
        (twin ? scene_.twin : scene_.physical) = std::move(snap);
        (twin ? twin_at_ : physical_at_) = Clock::now();
      }
      if (twin) wake_.notify_all();  // a frame that is due is drawn from this state now
    };
  };
  twin_reader_ = std::make_unique<bus::FilteredReader<msg::VehicleState>>(
      ctx.bus(), bus::topics::twin_state, std::vector<std::string>{vehicle}, on_state(true));
  physical_reader_ = std::make_unique<bus::FilteredReader<msg::VehicleState>>(
      ctx.bus(), bus::topics::physical_state, std::vector<std::string>{vehicle}, on_state(false));
  link_reader_ = std::make_unique<bus::FilteredReader<msg::LinkStatus>>(
      ctx.bus(), bus::topics::link_status, std::vector<std::string>{vehicle},
      [this, vehicle](const msg::LinkStatus& l, const bus::SampleMeta& m) {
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
  ws.max_message_bytes = 1024;  // the longest valid message (a head pose with view and stereo) is ~250 bytes
  ws.on_message = [this](const web::SessionPtr& s, std::string&& t, bool b) { on_control(s, std::move(t), b); };
  ws.on_close = [this](const web::SessionPtr& s) {
    std::lock_guard lock(mutex_);
    if (stereo_owner_ == s->id()) {  // a headset page that went away without asking for mono again
      stereo_ = config_.pipeline.stereo;
      stereo_owner_ = 0;
    }
    if (head_owner_ == s->id()) {  // its headset no longer steers the view
      head_.reset();
      head_owner_ = 0;
    }
    pose_budget_.erase(s->id());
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
    if (k != "view" && k != "stereo" && k != "head") return refuse("unknown field '" + k.substr(0, 32) + "' (view, stereo, head)");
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
  const auto head = j.find("head");
  if (!vp && !stereo && head == j.end()) return refuse("nothing asked: send view, stereo and/or head");
  // The pose is checked in full before anything of the message is applied: a refused message changes nothing.
  if (head != j.end()) {
    if (const auto why = take_head_pose(s, *head)) return refuse(*why);
  }
  std::lock_guard lock(mutex_);
  if (vp) viewpoint_ = *vp;
  if (stereo) {
    stereo_ = *stereo;
    stereo_owner_ = s->id();
    if (!*stereo && head_owner_ == s->id()) head_.reset();  // the session ended: the view stops following the head
  }
}

std::optional<std::string> RendererService::take_head_pose(const web::SessionPtr& s, const nlohmann::json& head) {
  if (head.is_null()) {  // the page lets go of the view
    std::lock_guard lock(mutex_);
    if (head_owner_ == s->id()) head_.reset();
    return std::nullopt;
  }
  if (!head.is_object()) return "field 'head' must be an object {orientation: [x, y, z, w], position: [x, y, z]} or null";
  for (const auto& [k, v] : head.items())
    if (k != "orientation" && k != "position") return "unknown field 'head." + k.substr(0, 32) + "' (orientation, position)";
  const auto numbers = [&](const char* key, std::size_t n, std::vector<double>& out) -> std::optional<std::string> {
    const auto it = head.find(key);
    if (it == head.end()) return std::string("field 'head.") + key + "' is missing";
    if (!it->is_array() || it->size() != n)
      return std::string("field 'head.") + key + "' must be an array of " + std::to_string(n) + " numbers";
    for (const auto& x : *it) {
      if (!x.is_number()) return std::string("field 'head.") + key + "' must hold numbers only";
      const double d = x.get<double>();
      if (!std::isfinite(d)) return std::string("field 'head.") + key + "' must be finite";
      out.push_back(d);
    }
    return std::nullopt;
  };
  std::vector<double> q, p;
  if (auto why = numbers("orientation", 4, q)) return why;
  if (auto why = numbers("position", 3, p)) return why;
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (std::abs(norm - 1.0) > 1e-3) {
    char b[96];
    std::snprintf(b, sizeof b, "field 'head.orientation' must be a unit quaternion (norm %.4g)", norm);
    return std::string(b);
  }
  const Eigen::Vector3d position(p[0], p[1], p[2]);
  if (position.norm() > 2.0) return std::string("field 'head.position' must be within 2 m of where the session began");

  std::lock_guard lock(mutex_);
  // A token bucket per session: max_head_pose_rate_hz on average, bursts of a fifth of a second.
  const auto now = Clock::now();
  auto& b = pose_budget_[s->id()];
  const double burst = std::max(1.0, config_.max_head_pose_rate_hz / 5.0);
  b.tokens = b.at == Clock::time_point{} ? burst
                                         : std::min(burst, b.tokens + config_.max_head_pose_rate_hz *
                                                                         std::chrono::duration<double>(now - b.at).count());
  b.at = now;
  if (b.tokens < 1.0) {
    ++head_poses_refused_;
    char r[96];
    std::snprintf(r, sizeof r, "head poses faster than %.0f per second", config_.max_head_pose_rate_hz);
    return std::string(r);
  }
  b.tokens -= 1.0;
  render::HeadPose h;
  h.orientation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
  h.position_m = position;
  head_ = h;
  head_owner_ = s->id();
  ++head_poses_;
  return std::nullopt;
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
                         {"frame_trigger", config_.trigger_on_twin_arrival ? "twin_arrival" : "timer"},
                         {"frames_on_twin_arrival", arrival_frames_},
                         {"frames_on_timer", timer_frames_},
                         {"overlap_stages", config_.overlap_stages},
                         {"head_pose", head_.has_value()},
                         {"twin_samples", twin_reader_ ? twin_reader_->stats().received : 0},
                         {"other_vehicle_samples", other_vehicle_samples_},
                         {"head_poses", head_poses_},
                         {"head_poses_refused", head_poses_refused_},
                         {"websocket_clients", server_.websocket_clients("/ws")},
                         {"mjpeg_clients", server_.mjpeg_clients()}})
      .dump();
}

void RendererService::publish(render::EncodedFrame& frame, std::uint32_t frame_number) {
  bool saving = false;
  {
    std::lock_guard lock(mutex_);
    saving = !config_.save_dir.empty() && saved_ < config_.save_max;
  }
  FrameHeader h;
  h.frame = frame_number;
  h.state_sequence = frame.code.sequence;
  h.state_stamp_ns = frame.code.stamp_us * 1000;
  h.width = static_cast<std::uint16_t>(frame.width);
  h.height = static_cast<std::uint16_t>(frame.height);
  h.stereo = frame.stereo;
  h.stamps = frame.stamps;
  if (frame.head) {
    h.head = true;
    const auto& q = frame.head->orientation;
    h.head_xyzw[0] = static_cast<float>(q.x());
    h.head_xyzw[1] = static_cast<float>(q.y());
    h.head_xyzw[2] = static_cast<float>(q.z());
    h.head_xyzw[3] = static_cast<float>(q.w());
  }
  h.sent_ns = wall_ns();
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
    std::lock_guard lock(mutex_);
    ++saved_;
  }
  const auto now = Clock::now();
  std::lock_guard lock(mutex_);
  if (fps_window_start_ == Clock::time_point{}) fps_window_start_ = now;
  latest_jpeg_ = std::move(jpeg);
  ++frames_;
  ++fps_window_frames_;
  if (now - fps_window_start_ >= std::chrono::seconds(2)) {
    fps_ = static_cast<double>(fps_window_frames_) / std::chrono::duration<double>(now - fps_window_start_).count();
    fps_window_start_ = now;
    fps_window_frames_ = 0;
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
  ctx_.log().info("vr.pipeline", {{"frame_trigger", config_.trigger_on_twin_arrival ? "twin_arrival" : "timer"},
                                  {"arrival_grace_ms", config_.arrival_grace_s * 1e3},
                                  {"overlap_stages", config_.overlap_stages}});

  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / config_.rate_hz));
  const auto grace = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(config_.arrival_grace_s));
  auto due = Clock::now();
  auto last = Clock::now();
  std::uint32_t frame_number = 0;
  // Stereo frames overlap their stages on two threads (the HUD and JPEG of frame k while frame k+1 is drawn);
  // mono ones too when configured. The finishing thread publishes.
  const auto sink = [&](render::EncodedFrame& f) { publish(f, ++frame_number); };
  std::unique_ptr<render::OverlappedPipeline> overlapped;
  if (config_.overlap_stages) overlapped = std::make_unique<render::OverlappedPipeline>(*pipeline, sink);
  render::EncodedFrame frame;
  const auto token = ctx_.stop().token();
  while (!token.stop_requested()) {
    {
      // Wait for the frame's slot on the rate's grid; with the arrival trigger, until the first twin state
      // that comes in once the slot opened (or due + grace without one).
      std::unique_lock lock(mutex_);
      wake_.wait_until(lock, token, due, [] { return false; });
      if (config_.trigger_on_twin_arrival && twin_at_ < due)
        wake_.wait_until(lock, token, due + grace, [&] { return twin_at_ >= due; });
    }
    if (token.stop_requested()) break;
    const auto now = Clock::now();
    due += period;
    if (due < now) due = now + period;  // behind: drop the frames we could not make, never burst
    bool saving = false;
    {
      std::lock_guard lock(mutex_);
      saving = !config_.save_dir.empty() && saved_ < config_.save_max;
    }
    const bool watched = server_.websocket_clients("/ws") + server_.mjpeg_clients() > 0;
    if (!watched && !saving && !config_.render_without_clients) {
      std::lock_guard lock(mutex_);
      ++skipped_idle_;
      continue;
    }
    render::SceneState scene;
    render::Viewpoint viewpoint;
    std::optional<render::HeadPose> head;
    bool stereo = false;
    {
      std::lock_guard lock(mutex_);
      const bool on_arrival = config_.trigger_on_twin_arrival && scene_.twin.valid && now - twin_at_ < grace;
      ++(on_arrival ? arrival_frames_ : timer_frames_);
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
      head = head_;
    }
    last = now;
    if (stereo != settings.stereo) {  // a client switched mono/stereo: a framebuffer of the other size
      overlapped.reset();             // finishes the frame in hand with the old pipeline first
      settings.stereo = stereo;
      pipeline = std::make_unique<render::FramePipeline>(gl, vehicle, world, settings);
      if (config_.overlap_stages) overlapped = std::make_unique<render::OverlappedPipeline>(*pipeline, sink);
      ctx_.log().info("vr.mode", {{"stereo", stereo},
                                  {"frame", std::to_string(settings.frame_width()) + "x" + std::to_string(settings.frame_height())}});
    }
    if (overlapped) {
      overlapped->submit(scene, viewpoint, head);
    } else {
      pipeline->render(scene, viewpoint, frame, head);
      sink(frame);
    }
  }
  overlapped.reset();
  ctx_.log().info("vr.stopped", {{"frames", frames_}, {"idle_ticks", skipped_idle_}});
}

}  // namespace vdt::vr_renderer
