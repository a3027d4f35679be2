#include "tools/eval/plot_canvas.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace mimic::tools::eval {

namespace {

const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kAxisColor(0, 0, 0);
const cv::Scalar kGridColor(225, 225, 225);
const cv::Scalar kLegendFrame(160, 160, 160);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr int kTickLength_px = 5;
constexpr int kLegendSwatch_px = 24;
constexpr int kLegendLine_px = 20;
constexpr int kLegendPad_px = 8;
constexpr int kLegendTextDrop_px = 5;  // text baseline below the swatch line
// Hiding a horizontal line (a bound) counts as hiding this many points.
constexpr std::size_t kHiddenLineWeight = 10;
// A range narrower than this is widened, so a constant series still gets an axis.
constexpr double kMinRange = 1e-12;
// A log axis spanning fewer decades than this also gets ticks at 2 and 5 times each decade.
constexpr double kFewDecades = 3.0;
constexpr double kFlatRangeFraction = 0.1;
constexpr double kFlatRangeMinHalf = 0.5;
// Gaps between a tick and its label, and around the axis labels and title.
constexpr int kTextGap_px = 4;
constexpr int kTitleBaseline_px = 20;  // above the plot area
constexpr int kXLabelBaseline_px = 20;  // above the bottom edge
constexpr int kYLabelLeft_px = 8;

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool valid() const { return lo <= hi; }
};

// Tick spacing 1, 2 or 5 times a power of ten giving about `target` ticks over the range.
double NiceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 5.0, 10.0}) {
    if (factor * power >= raw) return factor * power;
  }
  return 10.0 * power;
}

std::string FormatTick(double value, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  if (std::abs(value) < step * 1e-6) value = 0.0;  // no "-0.00"
  std::snprintf(buffer, sizeof(buffer), "%.*f", std::min(decimals, 9), value);
  return buffer;
}

void Widen(Range* r, double padding) {
  if (!r->valid()) {
    r->lo = 0.0;
    r->hi = 1.0;
  }
  double span = r->hi - r->lo;
  if (span < kMinRange) {
    // A tenth of the value, or half a unit around zero.
    const double half = std::max(std::abs(r->lo) * kFlatRangeFraction, kFlatRangeMinHalf);
    r->lo -= half;
    r->hi += half;
    span = r->hi - r->lo;
  }
  r->lo -= padding * span;
  r->hi += padding * span;
}

void DrawDashedLine(cv::Mat& image, cv::Point a, cv::Point b, const cv::Scalar& color,
                    int thickness, int dash) {
  const double length = std::hypot(b.x - a.x, b.y - a.y);
  const int segments = std::max(1, static_cast<int>(length / dash));
  for (int k = 0; k < segments; k += 2) {
    const double t0 = static_cast<double>(k) / segments;
    const double t1 = std::min(1.0, static_cast<double>(k + 1) / segments);
    cv::line(image, a + (b - a) * t0, a + (b - a) * t1, color, thickness, cv::LINE_AA);
  }
}

}  // namespace

Plot::Plot(std::string title, std::string x_label, std::string y_label, PlotStyle style)
    : title_(std::move(title)), x_label_(std::move(x_label)), y_label_(std::move(y_label)),
      style_(style) {}

void Plot::AddLine(const std::vector<double>& x, const std::vector<double>& y,
                   const cv::Scalar& bgr, const std::string& legend, int thickness_px) {
  Series s;
  s.kind = Kind::kLine;
  s.x = x;
  s.y = y;
  s.bgr = bgr;
  s.legend = legend;
  s.thickness_px = thickness_px;
  series_.push_back(s);
}

void Plot::AddPoints(const std::vector<double>& x, const std::vector<double>& y,
                     const cv::Scalar& bgr, const std::string& legend) {
  Series s;
  s.kind = Kind::kPoints;
  s.x = x;
  s.y = y;
  s.bgr = bgr;
  s.legend = legend;
  series_.push_back(s);
}

void Plot::AddLabeledMarkers(const std::vector<double>& x, const std::vector<double>& y,
                             const std::vector<std::string>& labels, const cv::Scalar& bgr,
                             const std::string& legend) {
  Series s;
  s.kind = Kind::kMarkers;
  s.x = x;
  s.y = y;
  s.labels = labels;
  s.bgr = bgr;
  s.legend = legend;
  series_.push_back(s);
}

void Plot::AddHorizontalLine(double y, const cv::Scalar& bgr, const std::string& legend,
                             bool dashed) {
  Series s;
  s.kind = Kind::kHorizontal;
  s.y = {y};
  s.bgr = bgr;
  s.legend = legend;
  s.dashed = dashed;
  series_.push_back(s);
}

cv::Mat Plot::Render() const {
  const PlotStyle& st = style_;
  cv::Mat image(st.height_px, st.width_px, CV_8UC3, kBackground);
  const cv::Rect area(st.margin_left_px, st.margin_top_px,
                      st.width_px - st.margin_left_px - st.margin_right_px,
                      st.height_px - st.margin_top_px - st.margin_bottom_px);
  const auto to_y = [&](double v) { return log_y_ ? (v > 0.0 ? std::log10(v) : NAN) : v; };

  Range rx, ry;
  for (const Series& s : series_) {
    for (const double v : s.x) rx.Add(v);
    for (const double v : s.y) ry.Add(to_y(v));
  }
  Widen(&rx, st.range_padding);
  Widen(&ry, st.range_padding);
  if (equal_aspect_) {
    // Grow the axis with fewer units per pixel until both match.
    const double ux = (rx.hi - rx.lo) / area.width;
    const double uy = (ry.hi - ry.lo) / area.height;
    if (ux > uy) {
      const double extra = (ux * area.height - (ry.hi - ry.lo)) / 2.0;
      ry.lo -= extra;
      ry.hi += extra;
    } else {
      const double extra = (uy * area.width - (rx.hi - rx.lo)) / 2.0;
      rx.lo -= extra;
      rx.hi += extra;
    }
  }
  const auto px = [&](double x, double y) {
    return cv::Point(
        static_cast<int>(std::lround(area.x + (x - rx.lo) / (rx.hi - rx.lo) * area.width)),
        static_cast<int>(std::lround(area.y + area.height - (y - ry.lo) / (ry.hi - ry.lo) * area.height)));
  };

  // Grid and ticks.
  const double step_x = NiceStep(rx.hi - rx.lo, st.target_ticks);
  for (double t = std::ceil(rx.lo / step_x) * step_x; t <= rx.hi; t += step_x) {
    const cv::Point p = px(t, ry.lo);
    cv::line(image, {p.x, area.y}, {p.x, area.y + area.height}, kGridColor, 1);
    cv::line(image, p, {p.x, p.y + kTickLength_px}, kAxisColor, 1);
    const std::string text = FormatTick(x_tick_sign_ * t, step_x);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, kFont, st.font_scale, 1, &baseline);
    cv::putText(image, text, {p.x - size.width / 2, p.y + kTickLength_px + size.height + kTextGap_px}, kFont,
                st.font_scale, kAxisColor, 1, cv::LINE_AA);
  }
  std::vector<double> y_ticks;
  double step_y = NiceStep(ry.hi - ry.lo, st.target_ticks);
  if (log_y_) {
    // Decades, and 2 and 5 times them when the axis spans only a few decades.
    const bool few_decades = ry.hi - ry.lo < kFewDecades;
    for (double decade = std::floor(ry.lo); decade <= ry.hi; decade += 1.0) {
      for (const double factor : {1.0, 2.0, 5.0}) {
        if (factor != 1.0 && !few_decades) continue;
        const double t = decade + std::log10(factor);
        if (t >= ry.lo && t <= ry.hi) y_ticks.push_back(t);
      }
    }
  } else {
    for (double t = std::ceil(ry.lo / step_y) * step_y; t <= ry.hi; t += step_y) y_ticks.push_back(t);
  }
  for (const double t : y_ticks) {
    const cv::Point p = px(rx.lo, t);
    cv::line(image, {area.x, p.y}, {area.x + area.width, p.y}, kGridColor, 1);
    cv::line(image, p, {p.x - kTickLength_px, p.y}, kAxisColor, 1);
    char buffer[32];
    std::snprintf(buffer, sizeof(buffer), "%g", std::pow(10.0, t));
    const std::string text = log_y_ ? std::string(buffer) : FormatTick(t, step_y);
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, kFont, st.font_scale, 1, &baseline);
    cv::putText(image, text, {p.x - kTickLength_px - size.width - kTextGap_px, p.y + size.height / 2},
                kFont, st.font_scale, kAxisColor, 1, cv::LINE_AA);
  }

  // Data, clipped to the plot area.
  cv::Mat plot_area = image(area);
  const cv::Point offset(area.x, area.y);
  for (const Series& s : series_) {
    if (s.kind == Kind::kHorizontal) {
      const double y = to_y(s.y[0]);
      if (!std::isfinite(y)) continue;
      const cv::Point a = px(rx.lo, y) - offset;
      const cv::Point b = px(rx.hi, y) - offset;
      if (s.dashed) {
        DrawDashedLine(plot_area, a, b, s.bgr, s.thickness_px, st.dash_length_px);
      } else {
        cv::line(plot_area, a, b, s.bgr, s.thickness_px, cv::LINE_AA);
      }
      continue;
    }
    bool have_previous = false;
    cv::Point previous;
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      const double y = to_y(s.y[i]);
      if (!std::isfinite(s.x[i]) || !std::isfinite(y)) {
        have_previous = false;  // a gap in a line
        continue;
      }
      const cv::Point p = px(s.x[i], y) - offset;
      switch (s.kind) {
        case Kind::kLine:
          if (have_previous) cv::line(plot_area, previous, p, s.bgr, s.thickness_px, cv::LINE_AA);
          break;
        case Kind::kPoints:
          cv::circle(plot_area, p, st.point_radius_px, s.bgr, cv::FILLED, cv::LINE_AA);
          break;
        case Kind::kMarkers:
          cv::drawMarker(plot_area, p, s.bgr, cv::MARKER_TILTED_CROSS, st.marker_size_px * 2, 2,
                         cv::LINE_AA);
          if (i < s.labels.size()) {
            cv::putText(plot_area, s.labels[i], p + cv::Point(st.marker_size_px, -st.marker_size_px),
                        kFont, st.font_scale, s.bgr, 1, cv::LINE_AA);
          }
          break;
        case Kind::kHorizontal:
          break;
      }
      previous = p;
      have_previous = true;
    }
  }

  // Frame, labels, title.
  cv::rectangle(image, area, kAxisColor, 1);
  int baseline = 0;
  const cv::Size title_size = cv::getTextSize(title_, kFont, st.title_font_scale, 2, &baseline);
  cv::putText(image, title_, {(st.width_px - title_size.width) / 2, st.margin_top_px - kTitleBaseline_px}, kFont,
              st.title_font_scale, kAxisColor, 2, cv::LINE_AA);
  const cv::Size x_size = cv::getTextSize(x_label_, kFont, st.font_scale, 1, &baseline);
  cv::putText(image, x_label_, {area.x + (area.width - x_size.width) / 2, st.height_px - kXLabelBaseline_px},
              kFont, st.font_scale, kAxisColor, 1, cv::LINE_AA);
  // The y label, written horizontally into a strip and rotated, reads bottom to top.
  const cv::Size y_size = cv::getTextSize(y_label_, kFont, st.font_scale, 1, &baseline);
  cv::Mat strip(y_size.height + baseline + kTextGap_px, y_size.width + kTextGap_px, CV_8UC3, kBackground);
  cv::putText(strip, y_label_, {kTextGap_px / 2, y_size.height + kTextGap_px / 2}, kFont, st.font_scale,
              kAxisColor, 1, cv::LINE_AA);
  cv::Mat rotated;
  cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
  const int label_x = kYLabelLeft_px;
  const int label_y = std::max(0, area.y + (area.height - rotated.rows) / 2);
  if (label_x + rotated.cols <= image.cols && label_y + rotated.rows <= image.rows) {
    rotated.copyTo(image(cv::Rect(label_x, label_y, rotated.cols, rotated.rows)));
  }

  // Legend, in the corner of the plot area that hides the fewest data points.
  std::vector<const Series*> entries;
  int legend_width = 0;
  for (const Series& s : series_) {
    if (s.legend.empty()) continue;
    entries.push_back(&s);
    legend_width = std::max(legend_width, cv::getTextSize(s.legend, kFont, st.font_scale, 1, &baseline).width);
  }
  if (!entries.empty()) {
    const int box_w = legend_width + kLegendSwatch_px + 3 * kLegendPad_px;
    const int box_h = static_cast<int>(entries.size()) * kLegendLine_px + kLegendPad_px;
    const int left = area.x + kLegendPad_px;
    const int right = area.x + area.width - box_w - kLegendPad_px;
    const int top = area.y + kLegendPad_px;
    const int bottom = area.y + area.height - box_h - kLegendPad_px;
    const cv::Rect corners[] = {{right, top, box_w, box_h}, {left, top, box_w, box_h},
                                {right, bottom, box_w, box_h}, {left, bottom, box_w, box_h}};
    std::size_t best_hidden = std::numeric_limits<std::size_t>::max();
    cv::Rect box = corners[0];
    for (const cv::Rect& corner : corners) {
      std::size_t hidden = 0;
      for (const Series& s : series_) {
        if (s.kind == Kind::kHorizontal) {
          const double y = to_y(s.y[0]);
          if (std::isfinite(y) && px(rx.lo, y).y >= corner.y && px(rx.lo, y).y < corner.y + corner.height) {
            hidden += kHiddenLineWeight;
          }
          continue;
        }
        for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
          const double y = to_y(s.y[i]);
          if (std::isfinite(s.x[i]) && std::isfinite(y) && corner.contains(px(s.x[i], y))) ++hidden;
        }
      }
      if (hidden < best_hidden) {
        best_hidden = hidden;
        box = corner;
      }
    }
    cv::rectangle(image, box, kBackground, cv::FILLED);
    cv::rectangle(image, box, kLegendFrame, 1);
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const Series& s = *entries[k];
      const int y = box.y + kLegendPad_px + static_cast<int>(k) * kLegendLine_px + kLegendLine_px / 2;
      const cv::Point a(box.x + kLegendPad_px, y);
      const cv::Point b(a.x + kLegendSwatch_px, y);
      switch (s.kind) {
        case Kind::kLine: cv::line(image, a, b, s.bgr, s.thickness_px, cv::LINE_AA); break;
        case Kind::kHorizontal:
          if (s.dashed) {
            DrawDashedLine(image, a, b, s.bgr, s.thickness_px, kLegendSwatch_px / 3);
          } else {
            cv::line(image, a, b, s.bgr, s.thickness_px, cv::LINE_AA);
          }
          break;
        case Kind::kPoints: cv::circle(image, (a + b) / 2, st.point_radius_px + 1, s.bgr, cv::FILLED); break;
        case Kind::kMarkers:
          cv::drawMarker(image, (a + b) / 2, s.bgr, cv::MARKER_TILTED_CROSS, st.marker_size_px, 2);
          break;
      }
      cv::putText(image, s.legend, {b.x + kLegendPad_px, y + kLegendTextDrop_px}, kFont, st.font_scale, kAxisColor, 1,
                  cv::LINE_AA);
    }
  }
  return image;
}

void Plot::Save(const std::string& path) const {
  bool ok = false;
  try {
    ok = cv::imwrite(path, Render());
  } catch (const cv::Exception& e) {
    core::ThrowFileError(path, std::string("cannot write the plot: ") + e.what());
  }
  if (!ok) core::ThrowFileError(path, "cannot write the plot");
}

}  // namespace mimic::tools::eval
