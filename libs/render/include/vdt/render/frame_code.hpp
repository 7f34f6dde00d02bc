// A code drawn into the pixels of every frame: the sequence and the source stamp of the state it was rendered
// from, so that a frame describes itself after JPEG, a browser's decode or a screen capture. 96 bits as black
// and white 8x8 blocks (aligned with JPEG's blocks, so q >= 50 keeps them), 24 columns by 4 rows, at the
// frame's top-left corner: sequence (32 bits), stamp in microseconds (56 bits), CRC-8 of both (8 bits), most
// significant bit first, row by row. tests/browser and bench/render decode it in JavaScript the same way.
#pragma once

#include <opencv2/core.hpp>

#include <cstdint>
#include <optional>

namespace vdt::render {

struct FrameCode {
  std::uint32_t sequence = 0;
  std::int64_t stamp_us = 0;  // UNIX epoch microseconds, 0 .. 2^56 - 1
  bool operator==(const FrameCode&) const = default;
};

inline constexpr int kFrameCodeBlock = 8;
inline constexpr int kFrameCodeColumns = 24;
inline constexpr int kFrameCodeRows = 4;

std::uint8_t crc8(const std::uint8_t* data, std::size_t size);
// Draws the code into an 8-bit image of 1, 3 or 4 channels; the image must hold 192 x 32 pixels at origin.
void draw_frame_code(cv::Mat& image, const FrameCode& code, cv::Point origin = {0, 0});
// Reads it back; nullopt when the CRC does not match (no code, or damaged).
std::optional<FrameCode> read_frame_code(const cv::Mat& image, cv::Point origin = {0, 0});

}  // namespace vdt::render
