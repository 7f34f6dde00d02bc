#pragma once

// The heading of a recorded VehicleState, and a heading series made fit to plot: unwrapped, so that a turn
// through north (0/360) or south (+-180) is one continuous line instead of a jump across the chart.

#include <span>
#include <vector>

#include "vdt/msg/common.h"

namespace vdt::cli {

// Heading (yaw of the body-to-NED quaternion, ZYX Euler) in degrees within (-180, 180]: degrees at the edge.
double heading_deg(const msg::Quaternion& q);

// Each heading shifted by the multiple of 360 degrees that puts it within 180 of the one before it, the first
// within 180 of `reference` (so that the twin's and the aircraft's lines of one flight start on the same
// turn). A non-finite heading stays non-finite (a gap in the line) and the next one follows the last finite.
std::vector<double> unwrap_degrees(std::span<const double> headings_deg, double reference_deg = 0.0);

}  // namespace vdt::cli
