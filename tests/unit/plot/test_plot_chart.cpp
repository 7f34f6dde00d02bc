// vdt::plot: round ticks, tick labels, input checks, and a chart PNG that holds its curves, axes and legend.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>

#include "vdt/plot/plot.hpp"

namespace plot = vdt::plot;

TEST(PlotTicks, RoundStepsCoverTheRange) {
  EXPECT_EQ(plot::nice_ticks(0, 10, 6), (std::vector<double>{0, 2, 4, 6, 8, 10}));
  const auto t = plot::nice_ticks(-0.13, 0.41, 6);
  ASSERT_GE(t.size(), 4u);
  EXPECT_GE(t.front(), -0.13);
  EXPECT_LE(t.back(), 0.41);
  EXPECT_NEAR(t[1] - t[0], 0.1, 1e-12);
  EXPECT_EQ(plot::nice_ticks(5, 5, 5).size(), 5u) << "a flat range is widened, not divided by zero";
  EXPECT_THROW(plot::nice_ticks(0, NAN), plot::PlotError);
  EXPECT_THROW(plot::nice_ticks(0, 1, 1), plot::PlotError);
}

TEST(PlotTicks, LabelsHaveTheDecimalsTheStepNeeds) {
  EXPECT_EQ(plot::format_tick(0.30000000000000004, 0.1), "0.3");
  EXPECT_EQ(plot::format_tick(250, 50), "250");
  EXPECT_EQ(plot::format_tick(-1e-17, 0.05), "0.00");
  EXPECT_EQ(plot::format_tick(-0.25, 0.05), "-0.25");
}

TEST(PlotChart, RejectsBadInput) {
  plot::Chart c({"t", {}, {}, 400, 300});
  EXPECT_THROW(c.add({"bad", {1, 2, 3}, {1, 2}}), plot::PlotError);
  EXPECT_THROW(plot::Chart({"tiny", {}, {}, 50, 50}), plot::PlotError);
  EXPECT_THROW(plot::save_stacked_png({}, "none.png"), plot::PlotError);
  c.add({"ok", {0, 1}, {0, 1}});
  EXPECT_THROW(c.save_png("/nonexistent-dir/x.png"), plot::PlotError);
}

TEST(PlotChart, DrawsEachSeriesInItsColourInsideTheAxes) {
  plot::ChartOptions o{"sine and cosine", {"time [s]", {}, {}}, {"value [-]", {}, {}}, 900, 400};
  plot::Chart c(o);
  plot::Series sine{"sin", {}, {}, plot::kBlue, 2}, cosine{"cos", {}, {}, plot::kOrange, 2};
  for (int i = 0; i <= 200; ++i) {
    const double t = i * 0.05;
    sine.x.push_back(t);
    sine.y.push_back(std::sin(t));
    cosine.x.push_back(t);
    cosine.y.push_back(i == 100 ? NAN : std::cos(t));  // a gap, not a crash
  }
  c.add(sine);
  c.add(cosine);
  const auto file = std::filesystem::path(::testing::TempDir()) / "vdt_plot_test.png";
  c.save_png(file);
  const cv::Mat img = cv::imread(file.string());
  ASSERT_EQ(img.cols, 900);
  ASSERT_EQ(img.rows, 400);
  auto count = [&](plot::Color col, int x0, int x1) {
    size_t n = 0;
    for (int y = 0; y < img.rows; ++y)
      for (int x = x0; x < x1; ++x) {
        const auto p = img.at<cv::Vec3b>(y, x);
        if (p[0] == col.b && p[1] == col.g && p[2] == col.r) ++n;
      }
    return n;
  };
  // Both curves span the plot's width: colour in the left and in the right half.
  EXPECT_GT(count(plot::kBlue, 100, 450), 200u);
  EXPECT_GT(count(plot::kBlue, 450, 870), 200u);
  EXPECT_GT(count(plot::kOrange, 100, 450), 200u);
  EXPECT_GT(count(plot::kOrange, 450, 870), 200u);
  // Nothing is drawn in the left margin but text (dark): no curve colour there.
  EXPECT_EQ(count(plot::kBlue, 0, 60), 0u);
  // Two stacked charts make one image of the summed height.
  const auto stacked = std::filesystem::path(::testing::TempDir()) / "vdt_plot_stacked.png";
  plot::save_stacked_png({c, c}, stacked);
  EXPECT_EQ(cv::imread(stacked.string()).rows, 800);
}
