#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "vdt/plot/plot.hpp"

namespace vdt::plot {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kTickScale = 0.5;
constexpr double kLabelScale = 0.6;
constexpr double kTitleScale = 0.75;
const cv::Scalar kInk(40, 40, 40);
const cv::Scalar kGrid(225, 225, 225);
constexpr int kShift = 4;  // curve points in 1/16 pixel: smooth slopes instead of one-pixel stairs

cv::Scalar bgr(Color c) {
  return cv::Scalar(c.b, c.g, c.r);
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return lo > hi; }
};

cv::Size text_size(const std::string& s, double scale, int thickness = 1) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, thickness, &baseline);
}

void put(cv::Mat& img, const std::string& s, cv::Point at, double scale, int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, kInk, thickness, cv::LINE_AA);
}

// Text turned 90 degrees counter-clockwise (a y-axis label), centred on centre.
void put_vertical(cv::Mat& img, const std::string& s, cv::Point centre, double scale) {
  const auto size = text_size(s, scale);
  cv::Mat strip(size.height + 8, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
  put(strip, s, cv::Point(2, size.height + 2), scale);
  cv::Mat turned;
  cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  cv::Rect where(centre.x - turned.cols / 2, centre.y - turned.rows / 2, turned.cols, turned.rows);
  where &= cv::Rect(0, 0, img.cols, img.rows);
  turned(cv::Rect(0, 0, where.width, where.height)).copyTo(img(where));
}

Range axis_range(const std::vector<Series>& series, bool x, const Axis& axis) {
  Range r;
  for (const auto& s : series)
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) r.add(x ? s.x[i] : s.y[i]);
  if (r.empty()) r = Range{0.0, 1.0};
  if (!x) {  // breathing room above and below the curves
    const double pad = (r.hi - r.lo) * 0.05;
    r.lo -= pad;
    r.hi += pad;
  }
  if (axis.min) r.lo = *axis.min;
  if (axis.max) r.hi = *axis.max;
  if (r.hi <= r.lo) {
    const double pad = r.lo == 0 ? 1.0 : std::abs(r.lo) * 0.1;
    r.lo -= pad;
    r.hi += pad;
  }
  return r;
}

void render(const Chart& chart, cv::Mat& img) {
  const auto& o = chart.options();
  const int left = 95, right = 25, top = o.title.empty() ? 20 : 45, bottom = 60;
  const cv::Rect box(left, top, img.cols - left - right, img.rows - top - bottom);
  if (box.width < 50 || box.height < 50) throw PlotError("chart '" + o.title + "': too small to draw");

  Range xr = axis_range(chart.series(), true, o.x);
  Range yr = axis_range(chart.series(), false, o.y);
  const auto xt = nice_ticks(xr.lo, xr.hi, std::max(3, box.width / 110));
  // The y axis starts and ends on a labelled value: widen it to whole tick steps.
  std::vector<double> yticks = nice_ticks(yr.lo, yr.hi, std::max(3, box.height / 60));
  if (yticks.size() >= 2 && !o.y.min && !o.y.max) {
    const double step = yticks[1] - yticks[0];
    yr.lo = std::floor(yr.lo / step + 1e-9) * step;
    yr.hi = std::ceil(yr.hi / step - 1e-9) * step;
    yticks.clear();
    for (double t = yr.lo; t <= yr.hi + step * 1e-6; t += step)
      yticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }

  auto px = [&](double x) { return box.x + (x - xr.lo) / (xr.hi - xr.lo) * box.width; };
  auto py = [&](double y) { return box.y + box.height - (y - yr.lo) / (yr.hi - yr.lo) * box.height; };

  // Grid and ticks.
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double t : xt) {
    const int x = static_cast<int>(std::lround(px(t)));
    if (x < box.x || x > box.x + box.width) continue;
    cv::line(img, {x, box.y}, {x, box.y + box.height}, kGrid, 1);
    cv::line(img, {x, box.y + box.height}, {x, box.y + box.height + 5}, kInk, 1);
    const auto label = format_tick(t, xstep);
    const auto sz = text_size(label, kTickScale);
    put(img, label, {x - sz.width / 2, box.y + box.height + 8 + sz.height}, kTickScale);
  }
  const double ystep = yticks.size() > 1 ? yticks[1] - yticks[0] : 1.0;
  for (double t : yticks) {
    const int y = static_cast<int>(std::lround(py(t)));
    if (y < box.y - 1 || y > box.y + box.height + 1) continue;
    cv::line(img, {box.x, y}, {box.x + box.width, y}, kGrid, 1);
    cv::line(img, {box.x - 5, y}, {box.x, y}, kInk, 1);
    const auto label = format_tick(t, ystep);
    const auto sz = text_size(label, kTickScale);
    put(img, label, {box.x - 8 - sz.width, y + sz.height / 2}, kTickScale);
  }
  if (yr.lo < 0 && yr.hi > 0) {  // the zero line helps reading signs of velocities
    const int y0 = static_cast<int>(std::lround(py(0)));
    cv::line(img, {box.x, y0}, {box.x + box.width, y0}, cv::Scalar(170, 170, 170), 1);
  }

  // Curves, clipped to the box.
  cv::Mat area = img(box);
  for (const auto& s : chart.series()) {
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() >= 2) cv::polylines(area, run, false, bgr(s.color), s.line_width, cv::LINE_AA, kShift);
      if (run.size() == 1)
        cv::circle(area, run[0], s.line_width << kShift, bgr(s.color), cv::FILLED, cv::LINE_AA, kShift);
      run.clear();
    };
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      run.emplace_back(static_cast<int>(std::lround((px(s.x[i]) - box.x) * (1 << kShift))),
                       static_cast<int>(std::lround((py(s.y[i]) - box.y) * (1 << kShift))));
    }
    flush();
  }
  cv::rectangle(img, box, kInk, 1);

  // Title and axis labels.
  if (!o.title.empty()) {
    const auto sz = text_size(o.title, kTitleScale, 2);
    put(img, o.title, {box.x + (box.width - sz.width) / 2, top - 15}, kTitleScale, 2);
  }
  if (!o.x.label.empty()) {
    const auto sz = text_size(o.x.label, kLabelScale);
    put(img, o.x.label, {box.x + (box.width - sz.width) / 2, img.rows - 10}, kLabelScale);
  }
  if (!o.y.label.empty()) put_vertical(img, o.y.label, {20, box.y + box.height / 2}, kLabelScale);

  // Legend, top right inside the box.
  std::vector<const Series*> named;
  for (const auto& s : chart.series())
    if (!s.label.empty()) named.push_back(&s);
  if (!named.empty()) {
    int w = 0;
    for (const auto* s : named) w = std::max(w, text_size(s->label, kTickScale).width);
    const int row = 22, pad = 8, sample = 28;
    const cv::Rect legend(box.x + box.width - (w + sample + 3 * pad), box.y + pad, w + sample + 2 * pad + pad,
                          static_cast<int>(named.size()) * row + pad);
    cv::rectangle(img, legend, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img, legend, cv::Scalar(160, 160, 160), 1);
    for (size_t i = 0; i < named.size(); ++i) {
      const int y = legend.y + pad + static_cast<int>(i) * row + row / 2 - 2;
      cv::line(img, {legend.x + pad, y}, {legend.x + pad + sample, y}, bgr(named[i]->color), 3, cv::LINE_AA);
      put(img, named[i]->label, {legend.x + 2 * pad + sample, y + 5}, kTickScale);
    }
  }
}

void write(const cv::Mat& img, const std::filesystem::path& file) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), img);
  } catch (const cv::Exception& e) {
    throw PlotError("cannot write " + file.string() + ": " + e.what());
  }
  if (!ok) throw PlotError("cannot write " + file.string() + " (is the directory there, is the name .png?)");
}

}  // namespace

Chart::Chart(ChartOptions options) : options_(std::move(options)) {
  if (options_.width < 200 || options_.height < 150)
    throw PlotError("chart '" + options_.title + "': at least 200 x 150 pixels, got " +
                    std::to_string(options_.width) + " x " + std::to_string(options_.height));
}

void Chart::add(Series series) {
  if (series.x.size() != series.y.size())
    throw PlotError("series '" + series.label + "': " + std::to_string(series.x.size()) + " x values but " +
                    std::to_string(series.y.size()) + " y values");
  if (series.line_width < 1) throw PlotError("series '" + series.label + "': line width must be at least 1");
  series_.push_back(std::move(series));
}

void Chart::save_png(const std::filesystem::path& file) const {
  save_stacked_png({*this}, file);
}

void save_stacked_png(const std::vector<Chart>& charts, const std::filesystem::path& file) {
  if (charts.empty()) throw PlotError("no chart to write to " + file.string());
  int width = 0, height = 0;
  for (const auto& c : charts) {
    width = std::max(width, c.options().width);
    height += c.options().height;
  }
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  int y = 0;
  for (const auto& c : charts) {
    cv::Mat panel = img(cv::Rect(0, y, c.options().width, c.options().height));
    render(c, panel);
    y += c.options().height;
  }
  write(img, file);
}

}  // namespace vdt::plot
