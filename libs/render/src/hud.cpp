#include "vdt/render/hud.hpp"

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "vdt/render/frame_code.hpp"

namespace vdt::render {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
// Plain 8-connected lines and text: anti-aliased ones cost 3 to 4 times as much here (15 ms against 4-5 ms per
// eye on the 2-core llvmpipe machine), a fixed cost per eye that stereo pays twice.
constexpr int kLine = cv::LINE_8;
const cv::Scalar kGreen(80, 255, 120, 255), kWhite(255, 255, 255, 255), kRed(255, 60, 50, 255),
    kAmber(255, 190, 40, 255), kDark(0, 0, 0, 255);

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

struct Painter {
  cv::Mat& img;
  cv::Rect area;
  double s;  // scale: 1 at a 720-pixel-high eye
  int thick() const { return std::max(1, static_cast<int>(std::lround(2 * s))); }
  cv::Point at(double x, double y) const {
    return {area.x + static_cast<int>(std::lround(x)), area.y + static_cast<int>(std::lround(y))};
  }
  void text(const std::string& t, double x, double y, const cv::Scalar& c, double size = 0.6) const {
    cv::putText(img, t, at(x + 1, y + 1), cv::FONT_HERSHEY_SIMPLEX, size * s, kDark, thick() + 1, kLine);
    cv::putText(img, t, at(x, y), cv::FONT_HERSHEY_SIMPLEX, size * s, c, thick(), kLine);
  }
  void line(double x0, double y0, double x1, double y1, const cv::Scalar& c, int t = 0) const {
    cv::line(img, at(x0, y0), at(x1, y1), c, t ? t : thick(), kLine);
  }
  void box(double x, double y, double w, double h, const cv::Scalar& c) const {
    cv::rectangle(img, cv::Rect(at(x, y), cv::Size(static_cast<int>(w), static_cast<int>(h))), c, thick());
  }
  void fill(double x, double y, double w, double h, const cv::Scalar& c) const {
    cv::rectangle(img, cv::Rect(at(x, y), cv::Size(static_cast<int>(w), static_cast<int>(h))), c, cv::FILLED);
  }
};

void attitude(const Painter& p, const EulerAngles& e) {
  const double w = p.area.width, h = p.area.height;
  const double cx = w / 2, cy = h / 2;
  const double px_per_deg = h / 60.0;
  const double c = std::cos(-e.roll), sn = std::sin(-e.roll);
  const auto rot = [&](double x, double y) {  // about the centre, by -roll
    return std::pair{cx + x * c - y * sn, cy + x * sn + y * c};
  };
  for (int deg = -30; deg <= 30; deg += 10) {
    const double y = (e.pitch * kDeg - deg) * px_per_deg;
    if (std::abs(y) > h * 0.35) continue;
    const double half = deg == 0 ? w * 0.22 : w * 0.07;
    auto [x0, y0] = rot(-half, y);
    auto [x1, y1] = rot(half, y);
    p.line(x0, y0, x1, y1, kGreen, deg == 0 ? p.thick() + 1 : 0);
    if (deg != 0) {
      auto [tx, ty] = rot(half + 8 * p.s, y + 5 * p.s);
      p.text(std::to_string(deg), tx, ty, kGreen, 0.45);
    }
  }
  // The aircraft symbol stays fixed.
  const double a = 40 * p.s;
  p.line(cx - 2 * a, cy, cx - a / 2, cy, kAmber);
  p.line(cx - a / 2, cy, cx, cy + a / 3, kAmber);
  p.line(cx, cy + a / 3, cx + a / 2, cy, kAmber);
  p.line(cx + a / 2, cy, cx + 2 * a, cy, kAmber);
}

// A vertical tape centred on value, with a box showing it; left or right side of the eye.
void tape(const Painter& p, double x, double value, double step, const std::string& label, bool right) {
  const double h = p.area.height, cy = h / 2, span = h * 0.5, px_per_unit = span / (step * 8);
  const double w = 70 * p.s;
  p.line(right ? x : x + w, cy - span / 2, right ? x : x + w, cy + span / 2, kGreen);
  const double first = std::floor((value - 4 * step) / step) * step;
  for (double v = first; v <= value + 4 * step; v += step) {
    const double y = cy - (v - value) * px_per_unit;
    if (std::abs(y - cy) > span / 2) continue;
    const double tick = 10 * p.s;
    if (right) {
      p.line(x, y, x + tick, y, kGreen);
      p.text(fmt("%.0f", v), x + tick + 4 * p.s, y + 5 * p.s, kGreen, 0.45);
    } else {
      p.line(x + w - tick, y, x + w, y, kGreen);
      p.text(fmt("%.0f", v), x + 4 * p.s, y + 5 * p.s, kGreen, 0.45);
    }
  }
  p.fill(x, cy - 14 * p.s, w, 28 * p.s, cv::Scalar(0, 0, 0, 255));
  p.box(x, cy - 14 * p.s, w, 28 * p.s, kWhite);
  p.text(fmt("%.1f", value), x + 6 * p.s, cy + 7 * p.s, kWhite, 0.6);
  p.text(label, x, cy - span / 2 - 10 * p.s, kGreen, 0.5);
}

void heading_tape(const Painter& p, double yaw_rad) {
  const double w = p.area.width, y = 56 * p.s, half = w * 0.25;
  const double hdg = std::fmod(yaw_rad * kDeg + 360.0, 360.0);
  const double px_per_deg = half / 45.0;
  p.line(w / 2 - half, y, w / 2 + half, y, kGreen);
  for (int d = static_cast<int>(hdg) - 45; d <= static_cast<int>(hdg) + 45; ++d) {
    if (d % 10) continue;
    const double x = w / 2 + (d - hdg) * px_per_deg;
    const int dd = (d % 360 + 360) % 360;
    p.line(x, y, x, y - (dd % 30 ? 6 : 12) * p.s, kGreen);
    if (dd % 30 == 0) {
      const char* names[] = {"N", "", "", "E", "", "", "S", "", "", "W", "", ""};
      const std::string t = names[dd / 30][0] ? names[dd / 30] : std::to_string(dd / 10);
      p.text(t, x - 6 * p.s, y - 16 * p.s, kGreen, 0.45);
    }
  }
  p.fill(w / 2 - 26 * p.s, y + 4 * p.s, 52 * p.s, 24 * p.s, cv::Scalar(0, 0, 0, 255));
  p.text(fmt("%03.0f", hdg), w / 2 - 20 * p.s, y + 22 * p.s, kWhite, 0.55);
}

}  // namespace

void draw_hud(cv::Mat& rgba, const cv::Rect& area, const SceneState& scene, Viewpoint viewpoint) {
  Painter p{rgba, area, area.height / 720.0};
  const auto& v = scene.twin.valid ? scene.twin : scene.physical;
  const auto e = euler_of(v.attitude);
  attitude(p, e);
  tape(p, 24 * p.s, v.airspeed_mps, 2.0, "IAS m/s", false);
  tape(p, area.width - 100 * p.s, -v.position_ned_m.z(), 5.0, "ALT m", true);
  heading_tape(p, e.yaw);

  // Left column below the frame code: mode, phase, arming, viewpoint.
  const double code_h = kFrameCodeRows * kFrameCodeBlock;
  double y = code_h + 30 * p.s;
  const double line_h = 24 * p.s;
  if (area.x == 0) y = std::max(y, code_h + 30.0);
  p.text("MODE " + v.flight_mode, 12 * p.s, y, kGreen);
  p.text("VTOL " + v.vtol_phase, 12 * p.s, y += line_h, kGreen);
  p.text(v.armed ? "ARMED" : "DISARMED", 12 * p.s, y += line_h, v.armed ? kAmber : kGreen);
  p.text("VIEW " + to_string(viewpoint), 12 * p.s, y += line_h, kWhite, 0.5);

  // Right column: engagement and link.
  const double rx = area.width - 250 * p.s;
  y = 30 * p.s;
  const auto& l = scene.link;
  p.text("ENG " + (l.valid ? l.engagement : std::string("NO LINK STATUS")), rx, y, l.engagement == "ENGAGED" ? kAmber : kGreen, 0.5);
  p.text(l.valid ? (l.link_up ? "LINK UP" : "LINK DOWN") : "LINK ?", rx, y += line_h, l.valid && l.link_up ? kGreen : kRed, 0.5);
  p.text("RTT " + fmt("%.0f ms", l.round_trip_time_s * 1e3) + "  LOSS " + fmt("%.0f%%", l.loss_ratio * 100), rx,
         y += line_h, kGreen, 0.5);
  p.text("SYNC " + fmt("%.2f m", l.sync_position_error_m), rx, y += line_h,
         l.sync_position_error_m > 2.0 ? kAmber : kGreen, 0.5);

  // Bottom: battery and ground speed.
  const double by = area.height - 20 * p.s;
  const double soc = std::clamp(v.battery_soc, 0.0, 1.0);
  p.text("BAT " + fmt("%.0f%%", soc * 100) + " " + fmt("%.1f V", v.battery_voltage_v), 12 * p.s, by,
         soc < 0.2 ? kRed : kGreen, 0.55);
  p.text("GS " + fmt("%.1f m/s", std::hypot(v.velocity_ned_mps.x(), v.velocity_ned_mps.y())) + "  VS " +
             fmt("%.1f m/s", -v.velocity_ned_mps.z()),
         area.width - 300 * p.s, by, kGreen, 0.55);

  if (scene.twin_stale()) {
    const double bw = 330 * p.s, bh = 44 * p.s;
    p.fill(area.width / 2 - bw / 2, area.height * 0.72, bw, bh, kRed);
    p.text(scene.twin.valid ? fmt("TWIN STALE %.1f s", scene.twin_age_s) : std::string("NO TWIN STATE"),
           area.width / 2 - bw / 2 + 14 * p.s, area.height * 0.72 + 31 * p.s, kWhite, 0.8);
  }
  if (l.valid && !l.link_up) p.text("AIRCRAFT LINK LOST", area.width / 2 - 120 * p.s, area.height * 0.68, kRed, 0.7);
}

}  // namespace vdt::render
