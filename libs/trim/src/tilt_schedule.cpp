#include "vdt/trim/tilt_schedule.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

namespace vdt::trim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

[[noreturn]] void fail(std::string_view source, const std::string& where, const std::string& reason) {
  throw TiltScheduleError(std::string(source) + (where.empty() ? "" : ", " + where) + ": " + reason);
}

double number(std::string_view source, const std::string& where, const std::string& text) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    fail(source, where, "'" + text + "' is not a number");
  }
  if (used != text.size() || !std::isfinite(v)) fail(source, where, "'" + text + "' is not a finite number");
  return v;
}

}  // namespace

TiltSchedule::TiltSchedule(std::vector<double> airspeeds_mps, std::vector<double> tilts_rad)
    : airspeeds_(std::move(airspeeds_mps)), tilts_(std::move(tilts_rad)) {
  if (airspeeds_.empty() || airspeeds_.size() != tilts_.size()) {
    throw TiltScheduleError("tilt schedule: needs at least one point and as many tilts as airspeeds (" +
                            std::to_string(airspeeds_.size()) + " airspeeds, " +
                            std::to_string(tilts_.size()) + " tilts)");
  }
  for (std::size_t i = 0; i < airspeeds_.size(); ++i) {
    const std::string at = "tilt schedule point " + std::to_string(i + 1) + ": ";
    if (!(airspeeds_[i] >= 0.0) || !std::isfinite(airspeeds_[i]))
      throw TiltScheduleError(at + "airspeed " + std::to_string(airspeeds_[i]) + " must be finite and >= 0");
    if (i > 0 && !(airspeeds_[i] > airspeeds_[i - 1]))
      throw TiltScheduleError(at + "airspeeds must be strictly increasing (" + std::to_string(airspeeds_[i]) +
                              " follows " + std::to_string(airspeeds_[i - 1]) + ")");
    if (!(tilts_[i] >= 0.0 && tilts_[i] <= std::numbers::pi / 2 + 1e-12))
      throw TiltScheduleError(at + "tilt " + std::to_string(tilts_[i] / kDeg) +
                              " deg must lie in [0, 90] deg");
    tilts_[i] = std::min(tilts_[i], std::numbers::pi / 2);
  }
}

double TiltSchedule::tilt_at(double v) const {
  if (v <= airspeeds_.front()) return tilts_.front();
  if (v >= airspeeds_.back()) return tilts_.back();
  const auto upper = std::upper_bound(airspeeds_.begin(), airspeeds_.end(), v);
  const auto i = static_cast<std::size_t>(upper - airspeeds_.begin()) - 1;
  const double f = (v - airspeeds_[i]) / (airspeeds_[i + 1] - airspeeds_[i]);
  return (1.0 - f) * tilts_[i] + f * tilts_[i + 1];
}

TiltSchedule parse_tilt_schedule(std::string_view text, std::string_view source) {
  std::vector<double> speeds, tilts;
  std::istringstream lines{std::string(text)};
  std::string line;
  int line_no = 0, item_no = 0;
  while (std::getline(lines, line)) {
    ++line_no;
    line = line.substr(0, line.find('#'));
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream items(line);
    std::string item;
    while (items >> item) {
      ++item_no;
      const std::string where = "line " + std::to_string(line_no) + ", item " + std::to_string(item_no);
      const auto colon = item.find(':');
      if (colon == std::string::npos)
        fail(source, where, "'" + item + "' is not of the form airspeed:tilt_deg");
      speeds.push_back(number(source, where, item.substr(0, colon)));
      tilts.push_back(number(source, where, item.substr(colon + 1)) * kDeg);
    }
  }
  if (speeds.empty()) fail(source, "", "no airspeed:tilt_deg points");
  try {
    return TiltSchedule(std::move(speeds), std::move(tilts));
  } catch (const TiltScheduleError& e) {
    fail(source, "", e.what());
  }
}

TiltSchedule load_tilt_schedule_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw TiltScheduleError("tilt schedule file '" + path + "': cannot be opened");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_tilt_schedule(text.str(), "tilt schedule file '" + path + "'");
}

TiltSchedule default_kp2_tilt_schedule() {
  return parse_tilt_schedule(
      "0:90, 2.5:76, 5:70, 7.5:68, 10:65, 12.5:54, 15:35, 17.5:22, 20:12, 22.5:5, 25:0",
      "default KP-2 tilt schedule");
}

}  // namespace vdt::trim
