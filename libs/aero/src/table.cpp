#include "vdt/aero/table.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>

#include "vdt/aero/error.hpp"
#include "vdt/aero/pchip.hpp"

namespace vdt::aero {
namespace {

std::string number(double x) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.17g", x);
  return buffer.data();
}

void validate_axis(const std::string& table, const TableAxis& axis) {
  const std::string what = "axis '" + std::string(name(axis.kind)) + "'";
  const auto& bp = axis.breakpoints;
  if (bp.size() < 2) {
    throw AeroDbError("", table,
                      what + " has " + std::to_string(bp.size()) + " breakpoint(s); at least 2 needed");
  }
  for (std::size_t i = 0; i < bp.size(); ++i) {
    if (!std::isfinite(bp[i])) {
      throw AeroDbError("", table, what + " breakpoint " + std::to_string(i) + " is not finite (NaN or Inf)");
    }
    if (i > 0 && !(bp[i] > bp[i - 1])) {
      throw AeroDbError("", table,
                        what + " breakpoints are not strictly increasing at index " + std::to_string(i) +
                            " (" + number(bp[i]) + " follows " + number(bp[i - 1]) + ")");
    }
  }
}

}  // namespace

std::string_view name(Interpolation i) noexcept {
  return i == Interpolation::kPchip ? "pchip" : "linear";
}

AxisLocation locate(std::span<const double> bp, double x) noexcept {
  AxisLocation loc{};
  const std::size_t n = bp.size();
  if (!(x >= bp.front())) {
    if (std::isnan(x)) {
      loc.t = std::numeric_limits<double>::quiet_NaN();
      loc.non_finite = true;
      return loc;
    }
    loc.clamped = x < bp.front();
    return loc;
  }
  if (x >= bp[n - 1]) {
    loc.index = static_cast<std::uint32_t>(n - 2);
    loc.t = 1.0;
    loc.clamped = x > bp[n - 1];
    return loc;
  }
  // Branch-light binary search: the first breakpoint greater than x bounds the interval.
  const auto upper = std::upper_bound(bp.begin() + 1, bp.end() - 1, x);
  const auto i = static_cast<std::size_t>(upper - bp.begin()) - 1;
  loc.index = static_cast<std::uint32_t>(i);
  loc.t = (x - bp[i]) / (bp[i + 1] - bp[i]);
  return loc;
}

Table::Table(std::string name, std::vector<TableAxis> axes, std::vector<double> data,
             Interpolation interpolation, std::vector<double> variance)
    : name_(std::move(name)),
      axes_(std::move(axes)),
      data_(std::move(data)),
      interpolation_(interpolation),
      variance_(std::move(variance)) {
  if (axes_.empty() || axes_.size() > kMaxTableRank) {
    throw AeroDbError("", name_,
                      "has " + std::to_string(axes_.size()) + " axes; 1 to " + std::to_string(kMaxTableRank) +
                          " are supported");
  }
  std::array<bool, kAxisKindCount> seen{};
  std::size_t expected = 1;
  std::string shape;
  for (const auto& axis : axes_) {
    validate_axis(name_, axis);
    auto& used = seen[static_cast<std::size_t>(axis.kind)];
    if (used)
      throw AeroDbError("", name_, "axis '" + std::string(vdt::aero::name(axis.kind)) + "' appears twice");
    used = true;
    expected *= axis.breakpoints.size();
    shape += (shape.empty() ? "" : " x ") + std::to_string(axis.breakpoints.size());
  }
  if (data_.size() != expected) {
    throw AeroDbError("", name_,
                      "shape mismatch: data has " + std::to_string(data_.size()) + " values but the axes (" +
                          shape + ") need " + std::to_string(expected));
  }
  for (std::size_t i = 0; i < data_.size(); ++i) {
    if (!std::isfinite(data_[i])) {
      throw AeroDbError("", name_, "data[" + std::to_string(i) + "] is not finite (NaN or Inf)");
    }
  }
  if (!variance_.empty() && variance_.size() != data_.size()) {
    throw AeroDbError("", name_,
                      "variance has " + std::to_string(variance_.size()) + " values but data has " +
                          std::to_string(data_.size()));
  }
  for (std::size_t i = 0; i < variance_.size(); ++i) {
    if (!std::isfinite(variance_[i]) || variance_[i] < 0.0) {
      throw AeroDbError("", name_, "variance[" + std::to_string(i) + "] is " + number(variance_[i]) +
                                       "; a variance is finite and non-negative");
    }
  }
  strides_.assign(axes_.size(), 1);
  for (std::size_t d = axes_.size() - 1; d > 0; --d)
    strides_[d - 1] = strides_[d] * axes_[d].breakpoints.size();
}

Table::Result Table::evaluate(std::span<const double> coords) const {
  if (coords.size() != axes_.size()) {
    throw std::invalid_argument("table '" + name_ + "' has " + std::to_string(axes_.size()) +
                                " axes but was given " + std::to_string(coords.size()) + " coordinates");
  }
  std::array<AxisLocation, kMaxTableRank> locations;
  Result result;
  for (std::size_t d = 0; d < axes_.size(); ++d) {
    locations[d] = locate(axes_[d].breakpoints, coords[d]);
    if (locations[d].clamped)
      result.clamped_axes = static_cast<std::uint8_t>(result.clamped_axes | (1u << d));
    result.non_finite = result.non_finite || locations[d].non_finite;
  }
  result.value = evaluate_located(std::span(locations.data(), axes_.size()));
  return result;
}

double Table::evaluate_located(std::span<const AxisLocation> locations) const noexcept {
  return interpolation_ == Interpolation::kPchip ? pchip(locations) : linear(locations);
}

namespace {

// Multilinear interpolation as nested lerps, the rank a template parameter so the recursion unrolls
// completely. (1 - t) a + t b rather than a + t (b - a): exact at t = 0 and t = 1, so clamped queries give
// the edge value.
template <std::size_t R>
double multilinear(const double* p, const std::size_t* strides, const AxisLocation* loc) noexcept {
  const double t = loc[0].t;
  if constexpr (R == 1) {
    return (1.0 - t) * p[0] + t * p[strides[0]];
  } else {
    const double a = multilinear<R - 1>(p, strides + 1, loc + 1);
    const double b = multilinear<R - 1>(p + strides[0], strides + 1, loc + 1);
    return (1.0 - t) * a + t * b;
  }
}

struct Stencil {
  const double* x;    // breakpoints of the stencil's first node
  std::size_t count;  // 2 to 4 nodes
  std::size_t cell;   // the cell's lower node inside the stencil
  double t;
};

// Tensor-product PCHIP: 1-D interpolation along axis 0 of values that are themselves interpolated along the
// remaining axes. p points at the stencil's first node on every axis.
template <std::size_t R>
double tensor_pchip(const double* p, const std::size_t* strides, const Stencil* st) noexcept {
  std::array<double, 4> y{};
  for (std::size_t j = 0; j < st[0].count; ++j) {
    if constexpr (R == 1) {
      y[j] = p[j * strides[0]];
    } else {
      y[j] = tensor_pchip<R - 1>(p + j * strides[0], strides + 1, st + 1);
    }
  }
  return pchip_segment(std::span(st[0].x, st[0].count), std::span<const double>(y.data(), st[0].count),
                       st[0].cell, st[0].t);
}

}  // namespace

double Table::linear(std::span<const AxisLocation> locations) const noexcept {
  const std::size_t rank = axes_.size();
  const double* p = data_.data();
  for (std::size_t d = 0; d < rank; ++d) p += locations[d].index * strides_[d];
  switch (rank) {
    case 1:
      return multilinear<1>(p, strides_.data(), locations.data());
    case 2:
      return multilinear<2>(p, strides_.data(), locations.data());
    case 3:
      return multilinear<3>(p, strides_.data(), locations.data());
    default:
      return multilinear<4>(p, strides_.data(), locations.data());
  }
}

double Table::pchip(std::span<const AxisLocation> locations) const noexcept {
  // Each axis contributes the cell and at most one neighbour on each side.
  const std::size_t rank = axes_.size();
  std::array<Stencil, kMaxTableRank> stencils{};
  const double* p = data_.data();
  for (std::size_t d = 0; d < rank; ++d) {
    const auto& bp = axes_[d].breakpoints;
    const std::size_t i = locations[d].index;
    const std::size_t first = i > 0 ? i - 1 : 0;
    const std::size_t last = std::min(i + 2, bp.size() - 1);
    stencils[d] = {bp.data() + first, last - first + 1, i - first, locations[d].t};
    p += first * strides_[d];
  }
  switch (rank) {
    case 1:
      return tensor_pchip<1>(p, strides_.data(), stencils.data());
    case 2:
      return tensor_pchip<2>(p, strides_.data(), stencils.data());
    case 3:
      return tensor_pchip<3>(p, strides_.data(), stencils.data());
    default:
      return tensor_pchip<4>(p, strides_.data(), stencils.data());
  }
}

}  // namespace vdt::aero
