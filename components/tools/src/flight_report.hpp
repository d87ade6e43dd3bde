#pragma once
// The report of one `mav fly --mission` flight (issue: "a self-contained HTML page with PNG
// figures"): report.html beside summary.json, topdown.png, the Fig. 6-style example frames and
// the charts drawn here from the summary (per-stage latency, CPU and memory per component).
#include <string>

#include <nlohmann/json.hpp>

namespace mav::tools {

/// Writes `out_dir`/latency.png, resources.png and report.html (temporary name, then renamed)
/// from `summary` (the summary.json content, with the "pipeline", "components", "frames" and
/// "intervention_events" sections the flight harness writes). Returns the page's path.
/// Throws std::runtime_error naming a file that cannot be written.
std::string write_flight_report(const std::string& out_dir, const nlohmann::ordered_json& summary);

/// `text` with &, <, >, " and ' escaped for HTML.
std::string html_escape(const std::string& text);

}  // namespace mav::tools
