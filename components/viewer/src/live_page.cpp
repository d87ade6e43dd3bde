#include "mav_viewer/live_page.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "mav_viewer/base64.hpp"
#include <string_view>

namespace mav::viewer {

namespace {

std::string html_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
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

void replace_all(std::string& text, std::string_view key, const std::string& value) {
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + value.size())) {
    text.replace(at, key.size(), value);
  }
}

// The page. Absolute positions (PageLayout) so a screenshot's regions are known; the script
// keeps one request in flight and gets an image only when its sequence number changed.
constexpr std::string_view kPage = R"HTML(<!doctype html>
<html lang="en"><head><meta charset="utf-8"><title>@VEHICLE@ live view</title>
<style>
body{margin:0;background:#111;color:#ddd;font:13px/1.35 sans-serif;width:1280px;height:900px;position:relative;overflow:hidden}
#bar{position:absolute;left:0;top:0;width:1264px;height:36px;padding:0 8px;display:flex;align-items:center;gap:18px;background:#1d1d1d}
#bar b{color:#fff}
.pane{position:absolute;background:#000;overflow:hidden}
.pane img{display:block;width:100%;height:100%;object-fit:contain}
.cap{position:absolute;left:6px;top:4px;color:#eee;background:rgba(0,0,0,.55);padding:1px 5px;font-size:12px}
#side{position:absolute;left:380px;top:530px;width:890px;height:360px;overflow:hidden}
table{border-collapse:collapse;margin-bottom:10px}
td,th{padding:2px 10px 2px 0;text-align:left;font-variant-numeric:tabular-nums}
th{color:#999;font-weight:normal}
.ok{color:#7d7}.bad{color:#f77}
.legend span{display:inline-block;width:10px;height:10px;margin:0 4px 0 12px;vertical-align:middle}
</style></head>
<body>
<div id="bar"><b>@VEHICLE@ live view</b><span>frame <b id="frame">0</b></span><span>page <b id="hz">0.0</b> Hz</span>
<span id="status">connecting</span><span>@FOXGLOVE@</span></div>
<div class="pane" style="left:0;top:40px;width:640px;height:480px"><img id="camera" alt=""><div class="cap">front camera</div></div>
<div class="pane" style="left:640px;top:40px;width:640px;height:480px"><img id="depth" alt=""><div class="cap">estimated depth (near red, far blue)</div></div>
<div class="pane" style="left:0;top:530px;width:360px;height:360px"><img id="map" alt=""><div class="cap">map, top down</div></div>
<div id="side">
<div class="legend"><span style="background:#ff00ff"></span>chosen trajectory<span style="background:#646464"></span>library
<span style="background:#00ffff"></span>estimated path<span style="background:#50c850"></span>ground truth<span style="background:#c8c8c8"></span>obstacles (mean)<span style="background:#e64646"></span>near</div>
<table id="stages"></table><table id="components"></table></div>
<script>
"use strict";
const periodMs = @PERIOD_MS@;
const shown = {camera: 0, depth: 0, map: 0};
const updates = [];
let tablesAt = -1e9;
function text(id, value) { document.getElementById(id).textContent = value; }
// One request per update, given up after 2 s so a lost response cannot stop the loop: the
// status, and each image newer than the one shown.
function get(path) { return fetch(path, {cache: "no-store", signal: AbortSignal.timeout(2000)}); }
function show(s) {
  let got = false;
  for (const name of ["camera", "depth", "map"]) {
    const im = s.images && s.images[name];
    if (!im) continue;
    document.getElementById(name).src = "data:" + im.type + ";base64," + im.data;
    shown[name] = im.seq;
    got = true;
  }
  return got;
}
function cell(row, value, cls) { const td = row.insertCell(); td.textContent = value; if (cls) td.className = cls; }
function tables(s) {
  const st = document.getElementById("stages");
  st.innerHTML = "<tr><th>stage</th><th>topic</th><th>rate</th><th>samples</th><th>last</th></tr>";
  for (const x of s.stages) {
    const row = st.insertRow();
    cell(row, x.name); cell(row, x.topic); cell(row, x.rate_hz.toFixed(1) + " Hz");
    cell(row, x.count); cell(row, x.age_s < 0 ? "never" : x.age_s.toFixed(1) + " s ago", x.age_s >= 0 && x.age_s < 2 ? "ok" : "bad");
  }
  const ct = document.getElementById("components");
  ct.innerHTML = "<tr><th>component</th><th>state</th><th>cpu</th><th>memory</th></tr>";
  for (const c of s.components) {
    const row = ct.insertRow();
    cell(row, c.name); cell(row, c.state, c.state === "running" ? "ok" : "bad");
    cell(row, c.cpu_percent.toFixed(0) + " %"); cell(row, c.rss_mib.toFixed(0) + " MiB");
  }
}
async function tick() {
  const t0 = performance.now();
  try {
    const r = await get("/live.json?camera=" + shown.camera + "&depth=" + shown.depth + "&map=" + shown.map);
    const s = await r.json();
    if (show(s)) updates.push(t0);
    text("frame", s.frame);
    while (updates.length && t0 - updates[0] > 2000) updates.shift();
    text("hz", (updates.length / 2).toFixed(1));
    if (t0 - tablesAt > 500) {  // the tables are for reading: twice a second is plenty
      tablesAt = t0;
      text("status", "live: served " + s.page_rate_hz.toFixed(1) + " Hz, " + s.ws_clients + " Foxglove client(s)");
      tables(s);
    }
  } catch (e) {
    console.warn("live page: " + e);
    text("status", "no connection to the viewer");
  }
  setTimeout(tick, Math.max(0, periodMs - (performance.now() - t0)));
}
tick();
</script>
</body></html>
)HTML";

}  // namespace

std::string live_page_html(const LivePageInfo& info) {
  std::string page(kPage);
  replace_all(page, "@VEHICLE@", html_escape(info.vehicle_id));
  const double hz = info.poll_rate_hz > 0.0 ? info.poll_rate_hz : 30.0;
  replace_all(page, "@PERIOD_MS@", std::to_string(static_cast<int>(std::lround(1000.0 / hz))));
  replace_all(page, "@FOXGLOVE@",
              info.foxglove_url.empty() ? std::string() : "Foxglove: " + html_escape(info.foxglove_url));
  return page;
}

std::string live_status_json(const LiveStatus& status, std::span<const foxglove::StageRate> stages,
                             std::span<const foxglove::ComponentView> components,
                             std::span<const PageImage> images) {
  nlohmann::json j = nlohmann::json::parse(foxglove::stage_rates_json(status.t_ns, stages, components));
  j["frame"] = status.frame;
  j["camera_seq"] = status.camera_seq;
  j["depth_seq"] = status.depth_seq;
  j["map_seq"] = status.map_seq;
  j["page_rate_hz"] = status.page_rate_hz;
  j["ws_clients"] = status.ws_clients;
  j["ws_dropped"] = status.ws_dropped;
  nlohmann::json im = nlohmann::json::object();
  for (const PageImage& i : images) {
    if (!i.bytes) continue;
    im[i.name] = {{"seq", i.seq},
                  {"type", i.content_type},
                  {"data", base64(std::span<const std::uint8_t>(
                               reinterpret_cast<const std::uint8_t*>(i.bytes->data()), i.bytes->size()))}};
  }
  j["images"] = std::move(im);
  return j.dump();
}

}  // namespace mav::viewer
