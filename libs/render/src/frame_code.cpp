#include "vdt/render/frame_code.hpp"

#include <array>
#include <stdexcept>

namespace vdt::render {
namespace {

constexpr int kBits = kFrameCodeColumns * kFrameCodeRows;
static_assert(kBits == 96);

std::array<std::uint8_t, 11> payload(const FrameCode& c) {
  std::array<std::uint8_t, 11> b{};
  for (int i = 0; i < 4; ++i) b[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(c.sequence >> (24 - 8 * i));
  const auto s = static_cast<std::uint64_t>(c.stamp_us) & ((std::uint64_t{1} << 56) - 1);
  for (int i = 0; i < 7; ++i) b[static_cast<std::size_t>(4 + i)] = static_cast<std::uint8_t>(s >> (48 - 8 * i));
  return b;
}

cv::Rect block(cv::Point origin, int bit) {
  return {origin.x + (bit % kFrameCodeColumns) * kFrameCodeBlock, origin.y + (bit / kFrameCodeColumns) * kFrameCodeBlock,
          kFrameCodeBlock, kFrameCodeBlock};
}

}  // namespace

std::uint8_t crc8(const std::uint8_t* data, std::size_t size) {
  std::uint8_t crc = 0;  // polynomial 0x07 (CRC-8/SMBUS)
  for (std::size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k) crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x07 : crc << 1);
  }
  return crc;
}

void draw_frame_code(cv::Mat& image, const FrameCode& code, cv::Point origin) {
  if (image.depth() != CV_8U) throw std::invalid_argument("draw_frame_code: needs an 8-bit image");
  const cv::Rect all(origin.x, origin.y, kFrameCodeColumns * kFrameCodeBlock, kFrameCodeRows * kFrameCodeBlock);
  if ((all & cv::Rect(0, 0, image.cols, image.rows)) != all)
    throw std::invalid_argument("draw_frame_code: the image is too small for the 192 x 32 code");
  const auto p = payload(code);
  std::array<std::uint8_t, 12> bytes{};
  std::copy(p.begin(), p.end(), bytes.begin());
  bytes[11] = crc8(p.data(), p.size());
  for (int bit = 0; bit < kBits; ++bit) {
    const bool one = (bytes[static_cast<std::size_t>(bit / 8)] >> (7 - bit % 8)) & 1;
    image(block(origin, bit)).setTo(cv::Scalar::all(one ? 255 : 0));
  }
}

std::optional<FrameCode> read_frame_code(const cv::Mat& image, cv::Point origin) {
  if (image.depth() != CV_8U) return std::nullopt;
  if (origin.x + kFrameCodeColumns * kFrameCodeBlock > image.cols ||
      origin.y + kFrameCodeRows * kFrameCodeBlock > image.rows)
    return std::nullopt;
  std::array<std::uint8_t, 12> bytes{};
  for (int bit = 0; bit < kBits; ++bit) {
    const cv::Rect b = block(origin, bit);
    // The block's centre 4x4, averaged over the channels that carry colour.
    const cv::Scalar m = cv::mean(image(cv::Rect(b.x + 2, b.y + 2, 4, 4)));
    const int channels = std::min(image.channels(), 3);
    double v = 0;
    for (int c = 0; c < channels; ++c) v += m[c];
    if (v / channels > 127.5) bytes[static_cast<std::size_t>(bit / 8)] |= static_cast<std::uint8_t>(1 << (7 - bit % 8));
  }
  if (crc8(bytes.data(), 11) != bytes[11]) return std::nullopt;
  FrameCode c;
  for (int i = 0; i < 4; ++i) c.sequence = (c.sequence << 8) | bytes[static_cast<std::size_t>(i)];
  std::uint64_t s = 0;
  for (int i = 0; i < 7; ++i) s = (s << 8) | bytes[static_cast<std::size_t>(4 + i)];
  c.stamp_us = static_cast<std::int64_t>(s);
  return c;
}

}  // namespace vdt::render
