#include "mav_viewer/viewer_options.hpp"

#include <filesystem>

namespace mav::viewer {

namespace {

constexpr const char* kOwner = "viewer::ViewerOptions";

// An IPv4 dotted quad or an IPv6 literal (hex groups and colons): what the servers bind to. A
// host name is refused: which address it resolves to is not a decision the viewer should make.
bool is_ip_literal(const std::string& a) {
  if (a.empty() || a.size() > 45) return false;
  if (a.find(':') != std::string::npos) {
    for (char c : a) {
      const bool hex = (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F');
      if (!hex && c != ':' && c != '.') return false;
    }
    return true;
  }
  int parts = 0;
  std::size_t i = 0;
  while (i <= a.size()) {
    const std::size_t dot = a.find('.', i);
    const std::string part = a.substr(i, dot == std::string::npos ? std::string::npos : dot - i);
    if (part.empty() || part.size() > 3) return false;
    for (char c : part) {
      if (c < '0' || c > '9') return false;
    }
    if (std::stoi(part) > 255) return false;
    ++parts;
    if (dot == std::string::npos) break;
    i = dot + 1;
  }
  return parts == 4;
}

}  // namespace

void ViewerOptions::validate() const {
  if (!is_ip_literal(bind_address)) {
    throw config::ConfigError(kOwner, "bind_address", "an IPv4 or IPv6 address literal (127.0.0.1, ::1)",
                              "'" + bind_address + "'");
  }
  config::check_in_range(kOwner, "websocket_port", websocket_port, {-1, 65535});
  config::check_in_range(kOwner, "http_port", http_port, {-1, 65535});
  if (websocket_port > 0 && websocket_port == http_port) {
    throw config::ConfigError(kOwner, "http_port", "a port other than websocket_port", std::to_string(http_port));
  }
  config::check_in_range(kOwner, "page_rate_hz", page_rate_hz, {0.0, 60.0}, /*lower_open=*/true);
  config::check_in_range(kOwner, "max_client_buffer_kib", max_client_buffer_kib, {64.0, 1048576.0});
  config::check_in_range(kOwner, "page_idle_s", page_idle_s, {0.5, 3600.0});
  config::check_in_range(kOwner, "png_compression", png_compression, {0, 9});
  config::check_in_range(kOwner, "stale_after_s", stale_after_s, {0.5, 600.0});
  if (qos_profile.empty()) throw config::ConfigError(kOwner, "qos_profile", "a data_reader profile name", "''");
  depth_colours.validate();
  map.validate();
}

ViewerOptions ViewerOptions::from_config(const config::Node& node, const std::string& source_dir) {
  ViewerOptions o;
  node.reject_unknown_keys({"bind_address", "websocket_port", "http_port", "page_rate_hz", "max_client_buffer_kib",
                            "page_idle_s", "library", "qos_profile", "png_compression", "depth_colours", "map",
                            "stale_after_s"});
  o.bind_address = node.get_string("bind_address", o.bind_address);
  o.websocket_port = static_cast<int>(node.get_int("websocket_port", o.websocket_port, {-1, 65535}));
  o.http_port = static_cast<int>(node.get_int("http_port", o.http_port, {-1, 65535}));
  o.page_rate_hz = node.get_double("page_rate_hz", o.page_rate_hz, {0.0, 60.0});
  o.max_client_buffer_kib = node.get_double("max_client_buffer_kib", o.max_client_buffer_kib, {64.0, 1048576.0});
  o.page_idle_s = node.get_double("page_idle_s", o.page_idle_s, {0.5, 3600.0});
  o.library_file = node.get_string("library", o.library_file);
  o.qos_profile = node.get_string("qos_profile", o.qos_profile);
  o.png_compression = static_cast<int>(node.get_int("png_compression", o.png_compression, {0, 9}));
  o.stale_after_s = node.get_double("stale_after_s", o.stale_after_s, {0.5, 600.0});
  if (node.has("depth_colours")) {
    const config::Node d = node.child("depth_colours");
    d.reject_unknown_keys({"near_m", "far_m"});
    o.depth_colours.near_m = d.get_double("near_m", o.depth_colours.near_m);
    o.depth_colours.far_m = d.get_double("far_m", o.depth_colours.far_m);
  }
  if (node.has("map")) o.map = MapViewOptions::from_config(node.child("map"));
  if (!o.library_file.empty() && std::filesystem::path(o.library_file).is_relative()) {
    o.library_file = (std::filesystem::path(source_dir) / o.library_file).lexically_normal().string();
  }
  o.validate();
  return o;
}

}  // namespace mav::viewer
