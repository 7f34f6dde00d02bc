// JPEG through TurboJPEG's own API (2.2x faster than cv::imencode on the same library here), 4:2:0.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <memory>
#include <string>

namespace vdt::render {

class JpegEncoder {
 public:
  explicit JpegEncoder(int quality = 80, bool fast_dct = true);
  ~JpegEncoder();
  JpegEncoder(const JpegEncoder&) = delete;
  JpegEncoder& operator=(const JpegEncoder&) = delete;

  // Encodes an 8-bit RGBA (CV_8UC4) or RGB (CV_8UC3) image; appends the JPEG to out (which keeps any prefix).
  void encode(const cv::Mat& image, std::string& out);
  int quality() const { return quality_; }

 private:
  struct Handle;
  std::unique_ptr<Handle> handle_;
  int quality_;
  bool fast_dct_;
};

// Decodes a JPEG to RGBA (tests and tools).
cv::Mat decode_jpeg_rgba(const std::string& jpeg);

}  // namespace vdt::render
