#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vdt/aero/schema.hpp"

namespace vdt::aero {

inline constexpr std::size_t kMaxTableRank = 4;

// kLinear: multilinear. kPchip: tensor product of 1-D monotone piecewise-cubic Hermite interpolation
// (Fritsch-Carlson slopes with the Fritsch-Butland weighted harmonic mean, one-sided three-point end slopes;
// the same scheme as scipy.interpolate.PchipInterpolator): C1, reproduces linear data, no overshoot along an
// axis.
enum class Interpolation : std::uint8_t { kLinear, kPchip };
std::string_view name(Interpolation i) noexcept;  // "linear", "pchip"

struct TableAxis {
  AxisKind kind = AxisKind::kAlpha;
  std::vector<double> breakpoints;  // strictly increasing, finite, at least two
  friend bool operator==(const TableAxis&, const TableAxis&) = default;
};

// Where a query coordinate falls on an axis: interval [index, index + 1] at fraction t in [0, 1].
// Outside the breakpoints the coordinate is clamped to the edge (t = 0 or 1) and `clamped` is set;
// a NaN coordinate gives t = NaN (the value becomes NaN) and `non_finite` is set.
// No default member initialisers on purpose: the per-query scratch arrays of AxisLocation stay uninitialised
// until located (value-initialise, AxisLocation{}, when zeros are wanted).
struct AxisLocation {
  std::uint32_t index;
  double t;
  bool clamped;
  bool non_finite;
};

AxisLocation locate(std::span<const double> breakpoints, double x) noexcept;

// A gridded function of up to four axes. Data are stored row-major, the last axis varying fastest.
class Table {
 public:
  struct Result {
    double value = 0.0;
    std::uint8_t clamped_axes = 0;  // bit d set: coordinate d was outside axis d and was clamped
    bool non_finite = false;
  };

  // Validates everything it is given and throws AeroDbError naming the table and the defect. `variance`,
  // empty or one value per data point: how uncertain each value is (for a fused table, the kriging MSE), in
  // the squared unit of the data; finite and non-negative.
  Table(std::string name, std::vector<TableAxis> axes, std::vector<double> data,
        Interpolation interpolation = Interpolation::kLinear, std::vector<double> variance = {});

  const std::string& name() const noexcept { return name_; }
  std::size_t rank() const noexcept { return axes_.size(); }
  const TableAxis& axis(std::size_t d) const { return axes_.at(d); }
  const std::vector<TableAxis>& axes() const noexcept { return axes_; }
  std::span<const double> data() const noexcept { return data_; }
  std::span<const double> variance() const noexcept { return variance_; }
  bool has_variance() const noexcept { return !variance_.empty(); }
  Interpolation interpolation() const noexcept { return interpolation_; }

  // coords[d] is the coordinate along axis d; a wrong count throws std::invalid_argument.
  Result evaluate(std::span<const double> coords) const;
  // The hot path: the caller located each coordinate already (one location per axis, in axis order).
  double evaluate_located(std::span<const AxisLocation> locations) const noexcept;

  friend bool operator==(const Table&, const Table&) = default;

 private:
  double linear(std::span<const AxisLocation> locations) const noexcept;
  double pchip(std::span<const AxisLocation> locations) const noexcept;

  std::string name_;
  std::vector<TableAxis> axes_;
  std::vector<double> data_;
  Interpolation interpolation_;
  std::vector<double> variance_;
  std::vector<std::size_t> strides_;
};

}  // namespace vdt::aero
