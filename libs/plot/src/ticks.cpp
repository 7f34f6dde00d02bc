#include <cmath>
#include <cstdio>

#include "vdt/plot/plot.hpp"

namespace vdt::plot {

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) throw PlotError("nice_ticks: non-finite range");
  if (target < 2) throw PlotError("nice_ticks: at least 2 ticks wanted, got " + std::to_string(target));
  if (hi < lo) std::swap(lo, hi);
  if (hi == lo) {
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  // Of the round steps near the raw one, the one whose tick count comes closest to the target (ties: the
  // finer).
  const double raw = (hi - lo) / (target - 1);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  long best = -1;
  for (double f : {1.0, 2.0, 5.0, 10.0}) {
    const double s = f * mag;
    const long count = static_cast<long>(std::floor(hi / s + 1e-9) - std::ceil(lo / s - 1e-9)) + 1;
    const long miss = std::abs(count - target);
    if (best < 0 || miss < best) {
      best = miss;
      step = s;
    }
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step)
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  return ticks;
}

std::string format_tick(double value, double step) {
  int decimals = 0;
  if (step > 0 && step < 1) decimals = static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (decimals > 9) decimals = 9;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  std::string s(buf);
  // "-0.0" reads as a sign error on an axis.
  if (!s.empty() && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

Color palette(size_t i) {
  static constexpr Color colors[] = {kBlue, kOrange, kGreen, kVermillion, kPurple, kSky};
  return colors[i % (sizeof colors / sizeof colors[0])];
}

}  // namespace vdt::plot
