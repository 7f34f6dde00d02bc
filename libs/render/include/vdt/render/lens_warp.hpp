// Lens pre-warp for phone-in-viewer headsets: each eye is barrel-distorted so that the viewer's magnifying lens
// (pincushion) shows it straight. Cardboard's model: a screen point at radius r (tan-angle units) shows the
// texture point p (1 + k1 r^2 + k2 r^4). The maps are computed once; each frame costs one cv::remap.
#pragma once

#include <opencv2/core.hpp>

namespace vdt::render {

struct LensDistortion {
  double k1 = 0.441;  // Cardboard v1
  double k2 = 0.156;
  double tan_half_fov = 0.8391;  // tan(40 deg): screen radius 1 in tan-angle units at the eye's half width
};

class LensWarp {
 public:
  // Maps for a frame of `eyes` side-by-side eyes of eye_size each.
  LensWarp(cv::Size eye_size, int eyes, const LensDistortion& distortion);
  // dst must not alias src.
  void apply(const cv::Mat& src, cv::Mat& dst) const;
  // Where the output pixel (x, y) samples the input (float maps, for tests).
  cv::Point2f source_of(int x, int y) const;

 private:
  cv::Mat map_float_x_, map_float_y_;
  cv::Mat map_fixed_xy_, map_fixed_frac_;
};

}  // namespace vdt::render
