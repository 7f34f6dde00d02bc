#pragma once

#include <cstddef>
#include <span>

namespace vdt::aero {

// Monotone cubic Hermite interpolation on the cell [x[k], x[k+1]] of a stencil of 2 to 4 nodes, at fraction
// t. The stencil holds the cell and at most one neighbour on each side; the node slopes use only those, which
// is why a tensor-product table needs no more than a 4^rank neighbourhood. With two nodes it is linear
// interpolation.
double pchip_segment(std::span<const double> x, std::span<const double> y, std::size_t k, double t) noexcept;

}  // namespace vdt::aero
