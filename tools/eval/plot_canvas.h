#pragma once
// A small 2D line/scatter plot drawn with OpenCV, for the report's PNG figures: a title,
// axes with ticks, labels and units, a legend, optionally equal axis scales (maps) and a
// logarithmic y axis (NEES).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace mimic::tools::eval {

struct PlotStyle {
  int width_px = 1000;
  int height_px = 720;
  int margin_left_px = 95;
  int margin_right_px = 30;
  int margin_top_px = 55;
  int margin_bottom_px = 75;
  double font_scale = 0.5;
  double title_font_scale = 0.7;
  int target_ticks = 6;        // about this many ticks per axis
  double range_padding = 0.05;  // fraction of the data range added on each side
  int point_radius_px = 2;
  int marker_size_px = 9;
  int dash_length_px = 10;
};

class Plot {
 public:
  Plot(std::string title, std::string x_label, std::string y_label, PlotStyle style = {});

  void AddLine(const std::vector<double>& x, const std::vector<double>& y, const cv::Scalar& bgr,
               const std::string& legend, int thickness_px = 2);
  void AddPoints(const std::vector<double>& x, const std::vector<double>& y,
                 const cv::Scalar& bgr, const std::string& legend);
  // Large crosses with a text next to each (e.g. the marker ids).
  void AddLabeledMarkers(const std::vector<double>& x, const std::vector<double>& y,
                         const std::vector<std::string>& labels, const cv::Scalar& bgr,
                         const std::string& legend);
  void AddHorizontalLine(double y, const cv::Scalar& bgr, const std::string& legend,
                         bool dashed = true);

  // Same metres per pixel on both axes (for top-down maps).
  void SetEqualAspect() { equal_aspect_ = true; }
  // log10 y axis; values <= 0 are not drawn.
  void SetLogY() { log_y_ = true; }
  // The values are drawn as given, but tick labels show sign * value: with -1 an axis whose
  // coordinate grows to the left (x^W seen from above with z^W up the page) reads correctly.
  void SetXTickSign(double sign) { x_tick_sign_ = sign; }

  cv::Mat Render() const;
  // Throws core::Error naming the file when it cannot be written.
  void Save(const std::string& path) const;

 private:
  enum class Kind { kLine, kPoints, kMarkers, kHorizontal };
  struct Series {
    Kind kind = Kind::kLine;
    std::vector<double> x;
    std::vector<double> y;
    std::vector<std::string> labels;
    cv::Scalar bgr;
    std::string legend;
    int thickness_px = 2;
    bool dashed = false;
  };

  std::string title_;
  std::string x_label_;
  std::string y_label_;
  PlotStyle style_;
  std::vector<Series> series_;
  bool equal_aspect_ = false;
  bool log_y_ = false;
  double x_tick_sign_ = 1.0;
};

// Colours used across the report's plots (BGR).
namespace plot_colors {
inline const cv::Scalar kReference(60, 60, 60);
inline const cv::Scalar kEstimate(200, 90, 20);
inline const cv::Scalar kMarker(30, 30, 220);
inline const cv::Scalar kSecondary(40, 160, 40);
inline const cv::Scalar kBound(0, 140, 255);
}  // namespace plot_colors

}  // namespace mimic::tools::eval
