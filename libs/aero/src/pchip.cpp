#include "vdt/aero/pchip.hpp"

#include <array>
#include <cmath>

namespace vdt::aero {
namespace {

// Interior slope (Fritsch-Butland weighted harmonic mean): zero at a local extremum, so no overshoot.
// (w1 + w2) / (w1 / d0 + w2 / d1) written with a single division.
double interior_slope(double h0, double h1, double d0, double d1) noexcept {
  if (d0 * d1 <= 0.0) return 0.0;
  const double w1 = 2.0 * h1 + h0;
  const double w2 = h1 + 2.0 * h0;
  return (w1 + w2) * d0 * d1 / (w1 * d1 + w2 * d0);
}

// One-sided three-point end slope, limited to keep the end segment monotone (as scipy's PchipInterpolator).
double end_slope(double h0, double h1, double d0, double d1) noexcept {
  auto sign = [](double v) { return (v > 0.0) - (v < 0.0); };
  double m = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
  if (sign(m) != sign(d0)) {
    m = 0.0;
  } else if (sign(d0) != sign(d1) && std::fabs(m) > 3.0 * std::fabs(d0)) {
    m = 3.0 * d0;
  }
  return m;
}

}  // namespace

double pchip_segment(std::span<const double> x, std::span<const double> y, std::size_t k, double t) noexcept {
  const std::size_t n = x.size();
  std::array<double, 3> h{};
  std::array<double, 3> d{};
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = x[i + 1] - x[i];
    d[i] = (y[i + 1] - y[i]) / h[i];
  }
  // A node that ends the stencil is a true end of the axis whenever its slope is needed here: stencils stop
  // short of the cell's neighbours only at the axis ends, which is what makes this local rule the global
  // PCHIP.
  auto slope = [&](std::size_t j) {
    if (n == 2) return d[0];
    if (j == 0) return end_slope(h[0], h[1], d[0], d[1]);
    if (j == n - 1) return end_slope(h[n - 2], h[n - 3], d[n - 2], d[n - 3]);
    return interior_slope(h[j - 1], h[j], d[j - 1], d[j]);
  };
  const double m0 = slope(k);
  const double m1 = slope(k + 1);
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double h00 = 2.0 * t3 - 3.0 * t2 + 1.0;
  const double h10 = t3 - 2.0 * t2 + t;
  const double h01 = -2.0 * t3 + 3.0 * t2;
  const double h11 = t3 - t2;
  return h00 * y[k] + h10 * h[k] * m0 + h01 * y[k + 1] + h11 * h[k] * m1;
}

}  // namespace vdt::aero
