// Line charts as PNG files, for flight reports: axes with round-number ticks, grid, labels, title and legend.
// Knows nothing of DDS or of the message types: series are plain (x, y) vectors. Rendering uses OpenCV, which
// stays out of this header.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace vdt::plot {

class PlotError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Color {
  uint8_t r = 0, g = 0, b = 0;
};
// A colour-blind-safe palette (Okabe-Ito), in the order series are usually added.
inline constexpr Color kBlue{0, 114, 178};
inline constexpr Color kOrange{230, 159, 0};
inline constexpr Color kGreen{0, 158, 115};
inline constexpr Color kVermillion{213, 94, 0};
inline constexpr Color kPurple{204, 121, 167};
inline constexpr Color kSky{86, 180, 233};
Color palette(size_t i);

struct Series {
  std::string label;
  std::vector<double> x;
  std::vector<double> y;  // same length as x; non-finite values break the line
  Color color = kBlue;
  int line_width = 2;
};

struct Axis {
  std::string label;
  std::optional<double> min;  // default: from the data
  std::optional<double> max;
};

struct ChartOptions {
  std::string title;
  Axis x;
  Axis y;
  int width = 1200;  // pixels of one chart
  int height = 420;
};

// Round tick positions covering [lo, hi] (steps of 1, 2 or 5 times a power of ten), about `target` of them.
std::vector<double> nice_ticks(double lo, double hi, int target = 6);
// A tick label with as many decimals as the step needs (no "0.30000000000000004").
std::string format_tick(double value, double step);

class Chart {
 public:
  explicit Chart(ChartOptions options);
  // Throws PlotError if x and y differ in length.
  void add(Series series);
  const ChartOptions& options() const { return options_; }
  const std::vector<Series>& series() const { return series_; }
  // Writes the chart as a PNG; throws PlotError naming the file if it cannot be written.
  void save_png(const std::filesystem::path& file) const;

 private:
  ChartOptions options_;
  std::vector<Series> series_;
};

// Several charts one above the other in one PNG (e.g. velocity components and heading on a common time axis).
void save_stacked_png(const std::vector<Chart>& charts, const std::filesystem::path& file);

}  // namespace vdt::plot
