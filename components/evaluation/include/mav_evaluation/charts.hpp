#pragma once
// Pictures of results for people (the guide: "results come as pictures where a person would rather
// look"): grouped bar charts (the seed's Fig. 7 depth error per depth bin, Fig. 9 distances) and
// line plots (error time series as Fig. 8b/8c, top-down flight paths with equal axes), drawn with
// OpenCV into BGR images and written as PNG. No plotting library is packaged for C++ in Debian 12
// that fits; these are small and deterministic.
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace mav::evaluation {

/// A colour of the default palette (matplotlib's "tab10" order), BGR.
cv::Scalar palette_color(std::size_t index);

struct BarSeries {
  std::string name;
  std::vector<double> values;  ///< one per category; NaN draws no bar (and "n/a")
  cv::Scalar color_bgr = cv::Scalar(-1, -1, -1);  ///< negative: palette colour of the series index
  /// Error bar half-lengths (e.g. one standard error of the mean), one per category, drawn as
  /// value +- error with caps; empty: no error bars; NaN or 0: none on that bar.
  std::vector<double> errors = {};
  /// Per category: the value is only a lower bound (e.g. distance per intervention of a cell
  /// that had none): labelled ">= v" with an arrow up from the bar; empty: none is.
  std::vector<bool> lower_bounds = {};
};

/// A horizontal dashed line, e.g. a target ("<= 0.3 m").
struct ReferenceLine {
  double value = 0.0;
  std::string label;
};

struct BarChart {
  std::string title;
  std::string y_label;
  std::vector<std::string> categories;
  std::vector<BarSeries> series;
  std::vector<ReferenceLine> references;
  double y_max = 0.0;  ///< 0: from the data (and references), with head room
};

struct LineSeries {
  std::string name;
  std::vector<double> x, y;  ///< same length; non-finite points break the line
  cv::Scalar color_bgr = cv::Scalar(-1, -1, -1);
  int thickness_px = 2;
};

struct LinePlot {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<LineSeries> series;
  bool equal_aspect = false;  ///< one metre is as long on both axes (top-down paths)
};

/// Throws std::invalid_argument when a series' length (or its errors') does not match its
/// categories / x.
cv::Mat draw_bar_chart(const BarChart& chart, cv::Size size_px = cv::Size(900, 540));
cv::Mat draw_line_plot(const LinePlot& plot, cv::Size size_px = cv::Size(900, 540));

/// Writes `image` as PNG; throws std::runtime_error naming the path when it cannot.
void write_png(const std::string& path, const cv::Mat& image);

}  // namespace mav::evaluation
