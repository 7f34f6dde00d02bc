#include "vdt/render/lens_warp.hpp"

#include <opencv2/imgproc.hpp>

#include <stdexcept>

namespace vdt::render {

LensWarp::LensWarp(cv::Size eye_size, int eyes, const LensDistortion& d) {
  if (eye_size.width <= 0 || eye_size.height <= 0 || eyes < 1) throw std::invalid_argument("LensWarp: empty frame");
  const cv::Size size(eye_size.width * eyes, eye_size.height);
  map_float_x_.create(size, CV_32FC1);
  map_float_y_.create(size, CV_32FC1);
  const double half = eye_size.width / 2.0;  // radius 1 (tan-angle tan_half_fov) at the eye's half width
  for (int e = 0; e < eyes; ++e) {
    const double cx = e * eye_size.width + half, cy = eye_size.height / 2.0;
    for (int y = 0; y < size.height; ++y) {
      auto* mx = map_float_x_.ptr<float>(y);
      auto* my = map_float_y_.ptr<float>(y);
      for (int x = e * eye_size.width; x < (e + 1) * eye_size.width; ++x) {
        const double u = (x + 0.5 - cx) / half * d.tan_half_fov, v = (y + 0.5 - cy) / half * d.tan_half_fov;
        const double r2 = u * u + v * v;
        const double f = 1.0 + d.k1 * r2 + d.k2 * r2 * r2;
        double sx = cx + (x + 0.5 - cx) * f - 0.5, sy = cy + (y + 0.5 - cy) * f - 0.5;
        // Never sample the other eye: outside its own half is black.
        if (sx < e * eye_size.width || sx > (e + 1) * eye_size.width - 1) sx = -1e4;
        mx[x] = static_cast<float>(sx);
        my[x] = static_cast<float>(sy);
      }
    }
  }
  cv::convertMaps(map_float_x_, map_float_y_, map_fixed_xy_, map_fixed_frac_, CV_16SC2);
}

void LensWarp::apply(const cv::Mat& src, cv::Mat& dst) const {
  if (src.size() != map_float_x_.size()) throw std::invalid_argument("LensWarp: frame size differs from the maps'");
  cv::remap(src, dst, map_fixed_xy_, map_fixed_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0, 0, 0, 255));
}

cv::Point2f LensWarp::source_of(int x, int y) const {
  return {map_float_x_.at<float>(y, x), map_float_y_.at<float>(y, x)};
}

}  // namespace vdt::render
