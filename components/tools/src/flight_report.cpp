#include "flight_report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "mav_evaluation/charts.hpp"
#include "mav_files/atomic_file.hpp"

namespace mav::tools {

namespace {

double number(const nlohmann::ordered_json& j, const char* key, double fallback = NAN) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

std::string fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

std::string str(const nlohmann::ordered_json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end() || it->is_null()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

void write_latency_chart(const std::string& path, const nlohmann::ordered_json& pipeline) {
  evaluation::BarChart chart;
  chart.title = "latency from capture to each stage's output";
  chart.y_label = "ms";
  evaluation::BarSeries p50{"p50", {}, cv::Scalar(-1, -1, -1), {}}, p95{"p95", {}, cv::Scalar(-1, -1, -1), {}};
  for (const auto& s : pipeline["stages"]) {
    chart.categories.push_back(s["name"].get<std::string>());
    p50.values.push_back(number(s, "p50_ms"));
    p95.values.push_back(number(s, "p95_ms"));
  }
  chart.series = {p50, p95};
  chart.references = {{100.0, "target: camera to command p95 <= 100 ms"}};
  evaluation::write_png(path, evaluation::draw_bar_chart(chart, cv::Size(900, 420)));
}

void write_resource_chart(const std::string& path, const nlohmann::ordered_json& components) {
  evaluation::BarChart chart;
  chart.title = "CPU (% of one core, mean over the flight) and peak memory per component";
  chart.y_label = "% / MB";
  evaluation::BarSeries cpu{"cpu %", {}, cv::Scalar(-1, -1, -1), {}}, rss{"peak RSS MB", {}, cv::Scalar(-1, -1, -1), {}};
  for (const auto& [name, c] : components.items()) {
    chart.categories.push_back(name);
    cpu.values.push_back(number(c, "mean_cpu_percent", number(c, "cpu_percent")));
    rss.values.push_back(number(c, "peak_rss_mb"));
  }
  if (chart.categories.empty()) return;
  chart.series = {cpu, rss};
  evaluation::write_png(path, evaluation::draw_bar_chart(chart, cv::Size(900, 420)));
}

}  // namespace

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string write_flight_report(const std::string& out_dir, const nlohmann::ordered_json& j) {
  const auto has = [&](const char* k) { return j.contains(k) && !j[k].is_null(); };
  if (has("pipeline") && j["pipeline"].contains("stages") && !j["pipeline"]["stages"].empty())
    write_latency_chart(out_dir + "/latency.png", j["pipeline"]);
  if (has("components")) write_resource_chart(out_dir + "/resources.png", j["components"]);

  std::ostringstream h;
  const std::string title = "Flight: " + str(j, "mission") + ", mode " + str(j, "mode") + ", seed " + str(j, "seed");
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" << html_escape(title) << "</title>\n"
    << "<style>body{font-family:sans-serif;margin:2em;max-width:1100px}table{border-collapse:collapse;margin:1em 0}"
       "td,th{border:1px solid #bbb;padding:3px 9px;text-align:right}th{background:#eee}td:first-child,th:first-child"
       "{text-align:left}img{max-width:100%;border:1px solid #ccc}.bad{color:#b00;font-weight:bold}</style></head><body>\n";
  h << "<h1>" << html_escape(title) << "</h1>\n";
  h << "<p>" << html_escape(str(j, "end")) << " &mdash; the whole system as separate processes over DDS, written by "
    << "<code>mav fly --mission</code>; numbers in <a href=\"summary.json\">summary.json</a>, log in "
    << "<a href=\"flight.log\">flight.log</a>.</p>\n";

  // Headline: the paper's Fig. 9 figure.
  const bool lower_bound = j.value("distance_per_intervention_is_lower_bound", false);
  h << "<h2>Distance per intervention</h2>\n<table><tr><th>mode</th><th>speed m/s</th><th>autonomous m</th>"
       "<th>interventions</th><th>m per intervention</th><th>contacts</th><th>goal progress m</th><th>mean speed m/s</th>"
       "<th>sim s</th></tr>\n<tr><td>"
    << html_escape(str(j, "mode")) << "</td><td>" << fixed(number(j, "speed_mps"), 1) << "</td><td>"
    << fixed(number(j, "autonomous_distance_m"), 1) << "</td><td>" << str(j, "interventions") << "</td><td>"
    << (lower_bound ? "&ge; " : "") << fixed(number(j, "distance_per_intervention_m"), 1) << "</td><td"
    << (number(j, "contacts", 0) > 0 ? " class=\"bad\"" : "") << ">" << str(j, "contacts") << "</td><td>"
    << fixed(number(j, "goal_progress_m"), 1) << "</td><td>" << fixed(number(j, "mean_speed_mps"), 2) << "</td><td>"
    << fixed(number(j, "sim_time_s"), 1) << "</td></tr></table>\n";

  h << "<h2>Top-down</h2>\n<p>Forest (trunks), the flown path (red), interventions (orange), contacts "
       "(red discs).</p>\n<img src=\"topdown.png\" alt=\"top-down map of the flight\">\n";

  if (has("intervention_events") && !j["intervention_events"].empty()) {
    h << "<h3>Interventions</h3>\n<table><tr><th>#</th><th>t s</th><th>x m</th><th>y m</th><th>speed m/s</th>"
         "<th>reason</th><th>autonomous m since the previous</th></tr>\n";
    int i = 1;
    for (const auto& e : j["intervention_events"]) {
      h << "<tr><td>" << i++ << "</td><td>" << fixed(number(e, "t_s"), 1) << "</td><td>" << fixed(number(e, "x_m"), 1)
        << "</td><td>" << fixed(number(e, "y_m"), 1) << "</td><td>" << fixed(number(e, "speed_mps"), 2) << "</td><td>"
        << html_escape(str(e, "reason")) << "</td><td>" << fixed(number(e, "autonomous_since_previous_m"), 1)
        << "</td></tr>\n";
    }
    h << "</table>\n";
  }

  if (has("frames") && !j["frames"].empty()) {
    h << "<h2>Example frames (as the paper's Fig. 6)</h2>\n<p>Camera image | the direct VO's semi-dense depth | the "
         "true depth, both in inverted jet (near red, far blue, black: no estimate).</p>\n";
    for (const auto& f : j["frames"]) {
      h << "<p>t = " << fixed(number(f, "t_s"), 1) << " s: " << str(f, "valid_pixels")
        << " pixels with an estimate, median |error| / depth " << fixed(100.0 * number(f, "median_abs_rel_error"), 1)
        << " %<br><img src=\"" << html_escape(str(f, "file")) << "\" alt=\"example frame\"></p>\n";
    }
  }

  if (has("pipeline")) {
    const auto& p = j["pipeline"];
    h << "<h2>Pipeline: rates and latencies</h2>\n<p>Real-time factor " << fixed(number(p, "realtime_factor"), 3)
      << " (simulated / wall seconds); " << str(p, "camera_frames") << " camera frames; dropped by the VO "
      << fixed(100.0 * number(p, "vo_dropped_fraction"), 2)
      << " %. Latency from the moment the simulated world was at a frame's stamp to each stage's output of that "
         "frame (DDS source timestamps, one clock); step: from the previous stage.</p>\n"
      << "<table><tr><th>stage</th><th>frames</th><th>reached</th><th>rate Hz</th><th>p50 ms</th><th>p95 ms</th>"
         "<th>p99 ms</th><th>max ms</th><th>step p50 ms</th><th>step p95 ms</th></tr>\n";
    for (const auto& s : p["stages"]) {
      h << "<tr><td>" << html_escape(str(s, "name")) << "</td><td>" << str(s, "frames") << "</td><td>"
        << fixed(100.0 * number(s, "reached_fraction"), 1) << " %</td><td>" << fixed(number(s, "rate_hz"), 2)
        << "</td><td>" << fixed(number(s, "p50_ms"), 1) << "</td><td>" << fixed(number(s, "p95_ms"), 1) << "</td><td>"
        << fixed(number(s, "p99_ms"), 1) << "</td><td>" << fixed(number(s, "max_ms"), 1) << "</td><td>"
        << fixed(number(s, "step_p50_ms"), 1) << "</td><td>" << fixed(number(s, "step_p95_ms"), 1) << "</td></tr>\n";
    }
    h << "</table>\n";
    if (std::filesystem::exists(out_dir + "/latency.png")) h << "<img src=\"latency.png\" alt=\"latency per stage\">\n";
  }

  if (has("estimate_drift")) {
    const auto& d = j["estimate_drift"];
    h << "<h2>State estimate against the truth</h2>\n<p>The frame the controller and the planner fly in (the "
         "vehicle's own estimate, origin at take-off): largest position error "
      << fixed(number(d, "max_position_error_m"), 2) << " m (at the end " << fixed(number(d, "final_position_error_m"), 2)
      << " m), largest heading error " << fixed(number(d, "max_abs_yaw_error_deg"), 1) << "&deg; (at the end "
      << fixed(number(d, "final_yaw_error_deg"), 1) << "&deg;).</p>\n";
    if (std::filesystem::exists(out_dir + "/estimate_drift.png"))
      h << "<img src=\"estimate_drift.png\" alt=\"estimate error over time\">\n";
  }

  if (has("components")) {
    h << "<h2>Components</h2>\n<table><tr><th>component</th><th>state</th><th>mean CPU %</th><th>max CPU %</th>"
         "<th>peak RSS MB</th></tr>\n";
    for (const auto& [name, c] : j["components"].items()) {
      h << "<tr><td>" << html_escape(name) << "</td><td>" << html_escape(str(c, "state")) << "</td><td>"
        << fixed(number(c, "mean_cpu_percent", number(c, "cpu_percent")), 1) << "</td><td>"
        << fixed(number(c, "max_cpu_percent"), 1) << "</td><td>" << fixed(number(c, "peak_rss_mb"), 1) << "</td></tr>\n";
    }
    h << "</table>\n";
    if (std::filesystem::exists(out_dir + "/resources.png"))
      h << "<img src=\"resources.png\" alt=\"CPU and memory per component\">\n";
  }
  h << "</body></html>\n";

  const std::string path = out_dir + "/report.html";
  files::write_file_atomically(path, h.str());  // a browser never opens half a report
  return path;
}

}  // namespace mav::tools
