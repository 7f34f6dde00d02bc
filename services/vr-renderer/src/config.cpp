#include "vdt/vr_renderer/config.hpp"

#include <numbers>

namespace vdt::vr_renderer {
namespace {

bool loopback(const std::string& a) { return a.rfind("127.", 0) == 0 || a == "::1"; }

Eigen::Vector3d point3(const config::Node& n) {
  const auto v = n.as<std::vector<double>>();
  if (v.size() != 3) n.fail("a point is [north_m, east_m, down_m]");
  for (double x : v)
    if (!std::isfinite(x) || std::abs(x) > 1e5) n.fail("coordinates must be finite and within 100 km");
  return {v[0], v[1], v[2]};
}

}  // namespace

RendererConfig read_config(const config::Node& root) {
  RendererConfig c;
  c.route_ned_m = {{0, 0, -10}, {20, 0, -10}, {20, 20, -10}, {0, 20, -10}};
  const auto section = root.find("vr_renderer");
  if (!section) return c;
  const auto& s = *section;
  c.vehicle_id = s.get<std::string>("vehicle_id", c.vehicle_id);
  if (c.vehicle_id.empty() || c.vehicle_id.size() > 32) s.child("vehicle_id").fail("1..32 characters (the bus key)");
  if (s.has("geometry_file")) c.geometry_file = s.get_path("geometry_file");
  c.egl_platform = render::egl_platform_from(s.get_choice("egl_platform", {"auto", "device", "surfaceless"}, "auto"));
  c.rate_hz = s.get_in("rate_hz", 1.0, 120.0, c.rate_hz);
  c.trigger_on_twin_arrival = s.get_choice("frame_trigger", {"twin_arrival", "timer"}, "twin_arrival") == "twin_arrival";
  c.arrival_grace_s = s.get_in("arrival_grace_ms", 0.0, 100.0, c.arrival_grace_s * 1e3) / 1e3;
  c.overlap_stages = s.get<bool>("overlap_stages", c.overlap_stages);
  c.max_head_pose_rate_hz = s.get_in("max_head_pose_rate_hz", 1.0, 1000.0, c.max_head_pose_rate_hz);
  const auto vp = s.get_choice("viewpoint", {"chase", "cockpit", "ground", "top"}, "chase");
  c.viewpoint = *render::viewpoint_from(vp);
  auto& p = c.pipeline;
  p.stereo = s.get<bool>("stereo", p.stereo);
  p.width = static_cast<int>(s.get_in("width", 320, 3840, p.width));
  p.height = static_cast<int>(s.get_in("height", 200, 2160, p.height));
  p.eye_width = static_cast<int>(s.get_in("eye_width", 240, 2048, p.eye_width));
  p.eye_height = static_cast<int>(s.get_in("eye_height", 240, 2048, p.eye_height));
  p.hud = s.get<bool>("hud", p.hud);
  p.jpeg_quality = static_cast<int>(s.get_in("jpeg_quality", 50, 100, p.jpeg_quality));  // the frame code needs >= 50
  p.view.vertical_fov_rad = s.get_degrees("vertical_fov_deg", 20, 120, p.view.vertical_fov_rad);
  p.view.chase_distance_m = s.get_in("chase_distance_m", 1, 200, p.view.chase_distance_m);
  p.view.chase_height_m = s.get_in("chase_height_m", -50, 200, p.view.chase_height_m);
  p.view.top_height_m = s.get_in("top_height_m", 10, 2000, p.view.top_height_m);
  if (s.has("ground_observer_ned_m")) p.view.ground_observer_ned_m = point3(s.child("ground_observer_ned_m"));
  p.stereo_settings.ipd_m = s.get_in("ipd_m", 0.04, 0.08, p.stereo_settings.ipd_m);
  p.stereo_settings.convergence_m = s.get_in("convergence_m", 0.5, 1000, p.stereo_settings.convergence_m);
  if (auto l = s.find("lens_warp")) {
    p.lens_warp = l->get<bool>("enabled", false);
    p.lens.k1 = l->get_in("k1", -1.0, 2.0, p.lens.k1);
    p.lens.k2 = l->get_in("k2", -1.0, 2.0, p.lens.k2);
    p.lens.tan_half_fov = std::tan(l->get_degrees("half_fov_deg", 10, 80, std::atan(p.lens.tan_half_fov)));
  }
  c.stale_after_s = s.get_in("stale_after_s", 0.05, 10.0, c.stale_after_s);
  c.allow_remote = s.get<bool>("allow_remote", false);
  c.bind_address = s.get<std::string>("bind_address", c.bind_address);
  if (!loopback(c.bind_address) && !c.allow_remote)
    s.child("bind_address").fail(c.bind_address + " is not a loopback address; set allow_remote: true to serve other hosts");
  c.port = static_cast<std::uint16_t>(s.get_in("port", 0, 65535, c.port));
  c.render_without_clients = s.get<bool>("render_without_clients", false);
  if (auto r = s.find("route_ned_m")) {
    c.route_ned_m.clear();
    for (const auto& pt : r->elements()) c.route_ned_m.push_back(point3(pt));
  }
  if (auto w = s.find("world")) {
    c.world.terrain_half_size_m = w->get_in("terrain_half_size_m", 50, 5000, c.world.terrain_half_size_m);
    c.world.terrain_cells = static_cast<int>(w->get_in("terrain_cells", 4, 256, c.world.terrain_cells));
    c.world.hill_height_m = w->get_in("hill_height_m", 0, 500, c.world.hill_height_m);
    c.world.flat_radius_m = w->get_in("flat_radius_m", 0, 5000, c.world.flat_radius_m);
    c.world.vertiport_size_m = w->get_in("vertiport_size_m", 2, 100, c.world.vertiport_size_m);
    if (auto bs = w->find("buildings")) {
      c.world.buildings.clear();
      for (const auto& b : bs->elements()) {
        render::Building x;
        x.center_ne_m = {b.get_in("north_m", -5000, 5000), b.get_in("east_m", -5000, 5000)};
        x.size_m = {b.get_in("size_north_m", 0.5, 1000), b.get_in("size_east_m", 0.5, 1000)};
        x.height_m = b.get_in("height_m", 0.5, 1000);
        c.world.buildings.push_back(x);
      }
    }
  }
  if (auto f = s.find("save_frames")) {
    c.save_dir = f->get_path("dir");
    c.save_every = static_cast<int>(f->get_in("every", 1, 10000, c.save_every));
    c.save_max = static_cast<int>(f->get_in("max", 1, 100000, c.save_max));
  }
  return c;
}

}  // namespace vdt::vr_renderer
