#include "mav_evaluation/charts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "mav_files/atomic_file.hpp"

namespace mav::evaluation {

namespace {

const cv::Scalar kWhite(255, 255, 255), kBlack(0, 0, 0), kGrid(225, 225, 225), kText(40, 40, 40);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

/// Plot area inside the margins for axis labels, title and legend.
struct Frame {
  cv::Rect area;
  double x_min, x_max, y_min, y_max;
  int px(double x) const { return area.x + static_cast<int>(std::lround((x - x_min) / (x_max - x_min) * area.width)); }
  int py(double y) const {
    return area.y + area.height - static_cast<int>(std::lround((y - y_min) / (y_max - y_min) * area.height));
  }
};

cv::Scalar color_or_palette(const cv::Scalar& c, std::size_t index) { return c[0] < 0 ? palette_color(index) : c; }

std::string format_tick(double v) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(v) >= 100 || v == std::floor(v) ? "%.0f" : "%.2g", v);
  return text;
}

/// A "nice" tick step (1, 2 or 5 x 10^k) giving about `count` ticks over `span`.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * magnitude) return m * magnitude;
  }
  return 10.0 * magnitude;
}

void put_text(cv::Mat& image, const std::string& text, cv::Point at, double scale = 0.5, int thickness = 1) {
  cv::putText(image, text, at, kFont, scale, kText, thickness, cv::LINE_AA);
}

void put_centered(cv::Mat& image, const std::string& text, cv::Point centre, double scale = 0.5, int thickness = 1) {
  int baseline = 0;
  const cv::Size s = cv::getTextSize(text, kFont, scale, thickness, &baseline);
  put_text(image, text, cv::Point(centre.x - s.width / 2, centre.y + s.height / 2), scale, thickness);
}

void draw_y_axis(cv::Mat& image, const Frame& f, const std::string& label) {
  const double step = tick_step(f.y_max - f.y_min, 6);
  for (double y = std::ceil(f.y_min / step) * step; y <= f.y_max + 1e-9 * step; y += step) {
    const int py = f.py(y);
    cv::line(image, cv::Point(f.area.x, py), cv::Point(f.area.x + f.area.width, py), kGrid, 1);
    const std::string t = format_tick(std::abs(y) < 1e-12 ? 0.0 : y);
    int baseline = 0;
    const cv::Size s = cv::getTextSize(t, kFont, 0.45, 1, &baseline);
    put_text(image, t, cv::Point(f.area.x - s.width - 8, py + s.height / 2), 0.45);
  }
  // Vertical label: draw horizontally into a strip and rotate it.
  if (!label.empty()) {
    int baseline = 0;
    const cv::Size s = cv::getTextSize(label, kFont, 0.5, 1, &baseline);
    cv::Mat strip(s.height + baseline + 4, s.width + 4, CV_8UC3, kWhite);
    put_text(strip, label, cv::Point(2, s.height + 2), 0.5);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = 6, y = f.area.y + f.area.height / 2 - rotated.rows / 2;
    if (y >= 0 && y + rotated.rows <= image.rows && x + rotated.cols <= image.cols) {
      rotated.copyTo(image(cv::Rect(x, y, rotated.cols, rotated.rows)));
    }
  }
}

void draw_legend(cv::Mat& image, const Frame& f, const std::vector<std::pair<std::string, cv::Scalar>>& entries) {
  int y = f.area.y + 18;
  for (const auto& [name, color] : entries) {
    if (name.empty()) continue;
    int baseline = 0;
    const cv::Size s = cv::getTextSize(name, kFont, 0.45, 1, &baseline);
    const int x = f.area.x + f.area.width - s.width - 34;
    cv::rectangle(image, cv::Rect(x - 4, y - s.height - 4, s.width + 36, s.height + 10), kWhite, cv::FILLED);
    cv::rectangle(image, cv::Rect(x, y - s.height, 18, s.height), color, cv::FILLED);
    put_text(image, name, cv::Point(x + 24, y), 0.45);
    y += s.height + 12;
  }
}

void frame_box_and_title(cv::Mat& image, const Frame& f, const std::string& title) {
  cv::rectangle(image, f.area, kBlack, 1);
  if (!title.empty()) put_centered(image, title, cv::Point(image.cols / 2, 20), 0.6, 1);
}

}  // namespace

cv::Scalar palette_color(std::size_t index) {
  static constexpr unsigned char kTab10[10][3] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44},  {214, 39, 40},
                                                  {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {127, 127, 127},
                                                  {188, 189, 34},  {23, 190, 207}};
  const auto& c = kTab10[index % 10];
  return cv::Scalar(c[2], c[1], c[0]);
}

cv::Mat draw_bar_chart(const BarChart& chart, cv::Size size_px) {
  for (const BarSeries& s : chart.series) {
    if (s.values.size() != chart.categories.size()) {
      throw std::invalid_argument("bar chart '" + chart.title + "': series '" + s.name + "' has " +
                                  std::to_string(s.values.size()) + " values for " +
                                  std::to_string(chart.categories.size()) + " categories");
    }
    if (!s.lower_bounds.empty() && s.lower_bounds.size() != s.values.size()) {
      throw std::invalid_argument("draw_bar_chart: series '" + s.name + "' has " + std::to_string(s.lower_bounds.size()) +
                                  " lower-bound flags for " + std::to_string(s.values.size()) + " values");
    }
    if (!s.errors.empty() && s.errors.size() != s.values.size()) {
      throw std::invalid_argument("bar chart '" + chart.title + "': series '" + s.name + "' has " +
                                  std::to_string(s.errors.size()) + " errors for " +
                                  std::to_string(s.values.size()) + " values");
    }
  }
  const auto error_of = [](const BarSeries& s, std::size_t i) {
    return s.errors.empty() || !std::isfinite(s.errors[i]) ? 0.0 : std::abs(s.errors[i]);
  };
  cv::Mat image(size_px, CV_8UC3, kWhite);
  double top = chart.y_max;
  if (top <= 0.0) {
    for (const BarSeries& s : chart.series) {
      for (std::size_t i = 0; i < s.values.size(); ++i) {
        if (std::isfinite(s.values[i])) top = std::max(top, s.values[i] + error_of(s, i));
      }
    }
    for (const ReferenceLine& r : chart.references) top = std::max(top, r.value);
    // A lower bound's arrow and ">=" label stand above its bar; keep them clear of the legend.
    bool any_lower_bound = false;
    for (const BarSeries& s : chart.series) {
      for (const bool b : s.lower_bounds) any_lower_bound = any_lower_bound || b;
    }
    top = top > 0.0 ? top * (any_lower_bound ? 1.6 : 1.15) : 1.0;
  }
  const Frame f{cv::Rect(80, 40, size_px.width - 100, size_px.height - 100), 0.0, 1.0, 0.0, top};
  draw_y_axis(image, f, chart.y_label);
  const std::size_t groups = std::max<std::size_t>(1, chart.categories.size());
  const double group_w = static_cast<double>(f.area.width) / static_cast<double>(groups);
  const double bar_w = group_w * 0.8 / static_cast<double>(std::max<std::size_t>(1, chart.series.size()));
  for (std::size_t g = 0; g < chart.categories.size(); ++g) {
    const double x0 = f.area.x + group_w * static_cast<double>(g) + group_w * 0.1;
    for (std::size_t s = 0; s < chart.series.size(); ++s) {
      const double v = chart.series[s].values[g];
      const int left = static_cast<int>(x0 + bar_w * static_cast<double>(s)), right = static_cast<int>(x0 + bar_w * (s + 1.0)) - 2;
      if (!std::isfinite(v)) {
        put_centered(image, "n/a", cv::Point((left + right) / 2, f.py(0.0) - 12), 0.4);
        continue;
      }
      const int top_px = f.py(std::min(v, top));
      cv::rectangle(image, cv::Point(left, top_px), cv::Point(right, f.py(0.0)),
                    color_or_palette(chart.series[s].color_bgr, s), cv::FILLED);
      const double err = error_of(chart.series[s], g);
      int label_px = top_px;
      if (err > 0.0) {
        const int mid = (left + right) / 2, cap = std::max(3, (right - left) / 5);
        const int hi = f.py(std::min(v + err, top)), lo = f.py(std::max(v - err, 0.0));
        cv::line(image, cv::Point(mid, hi), cv::Point(mid, lo), kBlack, 1, cv::LINE_8);
        cv::line(image, cv::Point(mid - cap, hi), cv::Point(mid + cap, hi), kBlack, 1, cv::LINE_8);
        cv::line(image, cv::Point(mid - cap, lo), cv::Point(mid + cap, lo), kBlack, 1, cv::LINE_8);
        label_px = std::min(label_px, hi);
      }
      const bool lower_bound = !chart.series[s].lower_bounds.empty() && chart.series[s].lower_bounds[g];
      if (lower_bound) {  // the true value lies above: an arrow up from the bar's top
        const int mid = (left + right) / 2;
        cv::arrowedLine(image, cv::Point(mid, label_px - 2), cv::Point(mid, label_px - 22), kBlack, 1, cv::LINE_8, 0, 0.3);
        label_px -= 22;
      }
      put_centered(image, (lower_bound ? ">=" : "") + format_tick(v), cv::Point((left + right) / 2, label_px - 10), 0.4);
    }
    put_centered(image, chart.categories[g],
                 cv::Point(static_cast<int>(f.area.x + group_w * (g + 0.5)), f.area.y + f.area.height + 18), 0.5);
  }
  for (const ReferenceLine& r : chart.references) {
    const int py = f.py(r.value);
    for (int x = f.area.x; x < f.area.x + f.area.width; x += 14) {
      cv::line(image, cv::Point(x, py), cv::Point(std::min(x + 8, f.area.x + f.area.width), py), cv::Scalar(0, 0, 200), 1);
    }
    put_text(image, r.label, cv::Point(f.area.x + 6, py - 5), 0.45);
  }
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (std::size_t s = 0; s < chart.series.size(); ++s) {
    legend.emplace_back(chart.series[s].name, color_or_palette(chart.series[s].color_bgr, s));
  }
  frame_box_and_title(image, f, chart.title);
  draw_legend(image, f, legend);
  return image;
}

cv::Mat draw_line_plot(const LinePlot& plot, cv::Size size_px) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_min = x_min, y_max = -x_min;
  for (const LineSeries& s : plot.series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument("line plot '" + plot.title + "': series '" + s.name + "' has " +
                                  std::to_string(s.x.size()) + " x and " + std::to_string(s.y.size()) + " y values");
    }
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      y_min = std::min(y_min, s.y[i]);
      y_max = std::max(y_max, s.y[i]);
    }
  }
  if (!std::isfinite(x_min)) x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
  if (x_max - x_min < 1e-9) x_min -= 0.5, x_max += 0.5;
  if (y_max - y_min < 1e-9) y_min -= 0.5, y_max += 0.5;
  const double pad_y = 0.06 * (y_max - y_min);
  y_min -= pad_y;
  y_max += pad_y;
  cv::Mat image(size_px, CV_8UC3, kWhite);
  Frame f{cv::Rect(80, 40, size_px.width - 100, size_px.height - 100), x_min, x_max, y_min, y_max};
  if (plot.equal_aspect) {
    // Widen the shorter axis so one unit has the same pixel length on both.
    const double units_per_px = std::max((x_max - x_min) / f.area.width, (y_max - y_min) / f.area.height);
    const double xc = 0.5 * (x_min + x_max), yc = 0.5 * (y_min + y_max);
    f.x_min = xc - 0.5 * units_per_px * f.area.width;
    f.x_max = xc + 0.5 * units_per_px * f.area.width;
    f.y_min = yc - 0.5 * units_per_px * f.area.height;
    f.y_max = yc + 0.5 * units_per_px * f.area.height;
  }
  draw_y_axis(image, f, plot.y_label);
  const double step = tick_step(f.x_max - f.x_min, 8);
  for (double x = std::ceil(f.x_min / step) * step; x <= f.x_max + 1e-9 * step; x += step) {
    const int px = f.px(x);
    cv::line(image, cv::Point(px, f.area.y), cv::Point(px, f.area.y + f.area.height), kGrid, 1);
    put_centered(image, format_tick(std::abs(x) < 1e-12 ? 0.0 : x), cv::Point(px, f.area.y + f.area.height + 16), 0.45);
  }
  put_centered(image, plot.x_label, cv::Point(f.area.x + f.area.width / 2, size_px.height - 20), 0.5);
  std::vector<std::pair<std::string, cv::Scalar>> legend;
  for (std::size_t s = 0; s < plot.series.size(); ++s) {
    const LineSeries& series = plot.series[s];
    const cv::Scalar color = color_or_palette(series.color_bgr, s);
    legend.emplace_back(series.name, color);
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() >= 2) cv::polylines(image, run, false, color, series.thickness_px, cv::LINE_AA);
      if (run.size() == 1) cv::circle(image, run[0], series.thickness_px, color, cv::FILLED, cv::LINE_AA);
      run.clear();
    };
    for (std::size_t i = 0; i < series.x.size(); ++i) {
      if (!std::isfinite(series.x[i]) || !std::isfinite(series.y[i])) {
        flush();
        continue;
      }
      run.emplace_back(f.px(series.x[i]), f.py(series.y[i]));
    }
    flush();
  }
  frame_box_and_title(image, f, plot.title);
  draw_legend(image, f, legend);
  return image;
}

void write_png(const std::string& path, const cv::Mat& image) {
  files::AtomicFileWriter file(path);  // a report page never shows half a chart
  bool ok = false;
  try {
    ok = cv::imwrite(file.tmp_path().string(), image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("cannot write PNG " + path);
  try {
    file.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("cannot write PNG ") + e.what());
  }
}

}  // namespace mav::evaluation
