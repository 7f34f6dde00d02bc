#include "vdt/render/jpeg_encoder.hpp"

#include <turbojpeg.h>

#include <stdexcept>

namespace vdt::render {

struct JpegEncoder::Handle {
  tjhandle h = nullptr;
  ~Handle() {
    if (h) tjDestroy(h);
  }
};

JpegEncoder::JpegEncoder(int quality, bool fast_dct)
    : handle_(std::make_unique<Handle>()), quality_(quality), fast_dct_(fast_dct) {
  if (quality < 1 || quality > 100) throw std::invalid_argument("JPEG quality must be 1..100");
  handle_->h = tjInitCompress();
  if (!handle_->h) throw std::runtime_error(std::string("tjInitCompress: ") + tjGetErrorStr());
}

JpegEncoder::~JpegEncoder() = default;

void JpegEncoder::encode(const cv::Mat& image, std::string& out) {
  if (image.depth() != CV_8U || (image.channels() != 4 && image.channels() != 3) || !image.isContinuous())
    throw std::invalid_argument("JpegEncoder: needs a continuous 8-bit RGBA or RGB image");
  const int format = image.channels() == 4 ? TJPF_RGBX : TJPF_RGB;
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const int flags = fast_dct_ ? TJFLAG_FASTDCT : 0;
  if (tjCompress2(handle_->h, image.data, image.cols, 0, image.rows, format, &buffer, &size, TJSAMP_420, quality_,
                  flags) != 0) {
    if (buffer) tjFree(buffer);
    throw std::runtime_error(std::string("tjCompress2: ") + tjGetErrorStr2(handle_->h));
  }
  out.append(reinterpret_cast<const char*>(buffer), size);
  tjFree(buffer);
}

cv::Mat decode_jpeg_rgba(const std::string& jpeg) {
  tjhandle h = tjInitDecompress();
  if (!h) throw std::runtime_error("tjInitDecompress failed");
  int w = 0, ht = 0, sub = 0, cs = 0;
  const auto* data = reinterpret_cast<const unsigned char*>(jpeg.data());
  if (tjDecompressHeader3(h, data, jpeg.size(), &w, &ht, &sub, &cs) != 0) {
    tjDestroy(h);
    throw std::runtime_error("not a JPEG");
  }
  cv::Mat m(ht, w, CV_8UC4);
  const int rc = tjDecompress2(h, data, jpeg.size(), m.data, w, 0, ht, TJPF_RGBX, 0);
  tjDestroy(h);
  if (rc != 0) throw std::runtime_error("JPEG decode failed");
  return m;
}

}  // namespace vdt::render
