// The eval's plots checked for content (tools/eval/plot_canvas.h, report_plots.cpp): a known
// series rendered, and the colours at the pixels where the layout puts it, computed here from
// PlotStyle's margins and range padding; the axis range's ends, the log axis, and the
// trajectory plot's view from above (x^W growing to the left) read back from the PNG.

#include "tools/eval/plot_canvas.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "core/trajectory.h"
#include "tests/test_data.h"
#include "tools/eval/evaluation.h"
#include "tools/eval/report_files.h"

namespace mimic::tools::eval {
namespace {

// Where the layout puts a data point, from the style and the data range [lo, hi] on each axis
// (before the padding, which is added here: range_padding of the span on each side).
struct Layout {
  PlotStyle style;
  double x_lo = 0.0, x_hi = 0.0, y_lo = 0.0, y_hi = 0.0;

  Layout(const PlotStyle& s, double xlo, double xhi, double ylo, double yhi) : style(s) {
    const double px = s.range_padding * (xhi - xlo);
    const double py = s.range_padding * (yhi - ylo);
    x_lo = xlo - px;
    x_hi = xhi + px;
    y_lo = ylo - py;
    y_hi = yhi + py;
  }
  int width() const { return style.width_px - style.margin_left_px - style.margin_right_px; }
  int height() const { return style.height_px - style.margin_top_px - style.margin_bottom_px; }
  // Both axes at the same metres per pixel: the axis with fewer units per pixel grows about
  // its centre.
  void EqualAspect() {
    const double ux = (x_hi - x_lo) / width();
    const double uy = (y_hi - y_lo) / height();
    if (ux > uy) {
      const double extra = (ux * height() - (y_hi - y_lo)) / 2.0;
      y_lo -= extra;
      y_hi += extra;
    } else {
      const double extra = (uy * width() - (x_hi - x_lo)) / 2.0;
      x_lo -= extra;
      x_hi += extra;
    }
  }
  cv::Point Pixel(double x, double y) const {
    return {static_cast<int>(std::lround(style.margin_left_px + (x - x_lo) / (x_hi - x_lo) * width())),
            static_cast<int>(std::lround(style.margin_top_px + height() - (y - y_lo) / (y_hi - y_lo) * height()))};
  }
};

cv::Vec3b Bgr(const cv::Scalar& s) {
  return cv::Vec3b(static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2]));
}

// Anti-aliased lines: the exact colour is at the line's centre, within a pixel of the
// computed point (rounding), so look within `radius`.
bool ColorNear(const cv::Mat& image, const cv::Point& p, const cv::Scalar& color, int radius = 1) {
  const cv::Vec3b want = Bgr(color);
  for (int y = p.y - radius; y <= p.y + radius; ++y) {
    for (int x = p.x - radius; x <= p.x + radius; ++x) {
      if (x < 0 || y < 0 || x >= image.cols || y >= image.rows) continue;
      if (image.at<cv::Vec3b>(y, x) == want) return true;
    }
  }
  return false;
}

const cv::Scalar kLine(200, 90, 20);  // a colour nothing else in a plot uses

TEST(PlotContent, LineRunsThroughItsDataPixelsAndEndsAtTheRangeEnds) {
  const PlotStyle style;
  Plot plot("known line", "x", "y");
  // y = 3 - 0.5 x over x in [2, 10]: no legend, so nothing covers it.
  std::vector<double> x, y;
  for (int i = 0; i <= 8; ++i) {
    x.push_back(2.0 + i);
    y.push_back(3.0 - 0.5 * (2.0 + i));
  }
  plot.AddLine(x, y, kLine, "", 3);
  const cv::Mat image = plot.Render();
  ASSERT_EQ(image.size(), cv::Size(style.width_px, style.height_px));
  const Layout layout(style, 2.0, 10.0, -2.0, 2.0);
  // Along the line, between the vertices too.
  for (double t = 2.0; t <= 10.0; t += 0.25) {
    EXPECT_TRUE(ColorNear(image, layout.Pixel(t, 3.0 - 0.5 * t), kLine)) << "x = " << t;
  }
  // The data range's ends lie range_padding of the span inside the plot area's frame: the
  // line's ends are there, and nothing of it past them or mirrored.
  EXPECT_EQ(layout.Pixel(2.0, 2.0).x, style.margin_left_px + std::lround(0.05 / 1.1 * layout.width()));
  EXPECT_FALSE(ColorNear(image, layout.Pixel(1.6, 2.2), kLine, 2));
  EXPECT_FALSE(ColorNear(image, layout.Pixel(10.4, -2.2), kLine, 2));
  EXPECT_FALSE(ColorNear(image, layout.Pixel(2.0, -2.0), kLine, 2));  // the other diagonal
  EXPECT_FALSE(ColorNear(image, layout.Pixel(10.0, 2.0), kLine, 2));
  // The frame around the plot area (its last row inside the area) is black, the background outside it white.
  EXPECT_EQ(image.at<cv::Vec3b>(style.margin_top_px, style.width_px / 2), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(image.at<cv::Vec3b>(style.height_px - style.margin_bottom_px - 1, style.width_px / 2 + 3),
            cv::Vec3b(0, 0, 0));
  EXPECT_EQ(image.at<cv::Vec3b>(style.margin_top_px / 4, 2), cv::Vec3b(255, 255, 255));
}

TEST(PlotContent, LogAxisPutsEachDecadeAtTheSameHeight) {
  const PlotStyle style;
  Plot plot("log", "x", "y");
  plot.SetLogY();
  // 1, 10, 100 at x = 0, 1, 2: on a log axis equally spaced in height, the middle one
  // half way up (on a linear axis it would sit at a tenth).
  plot.AddPoints({0.0, 1.0, 2.0}, {1.0, 10.0, 100.0}, kLine, "");
  const cv::Mat image = plot.Render();
  const Layout layout(style, 0.0, 2.0, 0.0, 2.0);  // log10 of the values
  for (int k = 0; k <= 2; ++k) {
    EXPECT_TRUE(ColorNear(image, layout.Pixel(k, k), kLine)) << "decade " << k;
  }
  // Where a linear axis from 1 to 100 would put 10: 9/99 of the way up.
  EXPECT_FALSE(ColorNear(image, layout.Pixel(1.0, 2.0 * 9.0 / 99.0), kLine, 2));
}

TEST(PlotContent, TrajectoryFromAboveHasXGrowingToTheLeft) {
  // An estimate walking from (x, z) = (0, 0) to (2, 1) m, y^W up: seen from above with z up
  // the page, x grows to the left, so the walk goes up and to the left.
  EvalReport report;
  report.mode = "files";
  report.options.up = Eigen::Vector3d::UnitY();
  for (int i = 0; i <= 10; ++i) {
    core::StampedPose pose;
    pose.t_ns = i * 100000000LL;
    pose.p_RB = Eigen::Vector3d(0.2 * i, 0.0, 0.1 * i);
    report.estimate_aligned.push_back(pose);
  }
  test::ScopedTempDir dir("plot_content");
  const std::vector<std::string> files = WritePlots(report, dir.path());
  ASSERT_EQ(files, std::vector<std::string>{"trajectory_topdown.png"});
  const cv::Mat image = cv::imread(dir.Join("trajectory_topdown.png"));
  ASSERT_FALSE(image.empty());
  const PlotStyle style;
  // The page's horizontal coordinate is -x, its vertical one z; equal metres per pixel.
  Layout layout(style, -2.0, 0.0, 0.0, 1.0);
  layout.EqualAspect();
  for (int i = 0; i <= 10; ++i) {
    const double x_m = 0.2 * i, z_m = 0.1 * i;
    EXPECT_TRUE(ColorNear(image, layout.Pixel(-x_m, z_m), plot_colors::kEstimate)) << "pose " << i;
    // Mirrored (x to the right) it would be here instead (the same near the middle).
    if (std::abs(i - 5) > 1) {
      EXPECT_FALSE(ColorNear(image, layout.Pixel(x_m - 2.0, z_m), plot_colors::kEstimate, 2)) << i;
    }
  }
}

}  // namespace
}  // namespace mimic::tools::eval
