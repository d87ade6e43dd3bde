// The viewer's options: defaults valid, YAML read, bad values refused naming the key.
#include <gtest/gtest.h>

#include "mav_viewer/viewer_options.hpp"

using mav::config::ConfigError;
using mav::config::Node;
using mav::viewer::ViewerOptions;

namespace {
std::string key_refused(const std::string& yaml) {
  try {
    ViewerOptions::from_config(Node::from_string(yaml, "viewer.yaml"), "/src");
  } catch (const ConfigError& e) {
    return e.key();
  }
  return "accepted";
}
}  // namespace

TEST(ViewerOptions, DefaultsAreValidAndLoopbackOnly) {
  ViewerOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.bind_address, "127.0.0.1");
  EXPECT_EQ(o.websocket_port, 8765);
  EXPECT_EQ(o.http_port, 8080);
  const auto from_null = ViewerOptions::from_config(Node(), "/src");
  EXPECT_EQ(from_null.library_file, "/src/config/planner/library.txt");
}

TEST(ViewerOptions, ReadsEveryKey) {
  const auto o = ViewerOptions::from_config(
      Node::from_string("bind_address: '::1'\nwebsocket_port: 0\nhttp_port: -1\npage_rate_hz: 20\n"
                        "max_client_buffer_kib: 512\npage_idle_s: 1\nlibrary: ''\nqos_profile: tool\n"
                        "png_compression: 3\nstale_after_s: 5\ndepth_colours: {near_m: 1, far_m: 10}\n"
                        "map: {size_px: 400, span_m: 50}\n",
                        "viewer.yaml"),
      "/src");
  EXPECT_EQ(o.bind_address, "::1");
  EXPECT_EQ(o.websocket_port, 0);
  EXPECT_EQ(o.http_port, -1);
  EXPECT_EQ(o.page_rate_hz, 20.0);
  EXPECT_EQ(o.library_file, "");
  EXPECT_EQ(o.qos_profile, "tool");
  EXPECT_EQ(o.depth_colours.far_m, 10.0);
  EXPECT_EQ(o.map.size_px, 400);
}

TEST(ViewerOptions, RefusesBadValuesByKey) {
  EXPECT_EQ(key_refused("bind_address: localhost\n"), "bind_address");
  EXPECT_EQ(key_refused("bind_address: 256.0.0.1\n"), "bind_address");
  EXPECT_EQ(key_refused("bind_address: 1.2.3\n"), "bind_address");
  EXPECT_EQ(key_refused("websocket_port: 70000\n"), "websocket_port");
  EXPECT_EQ(key_refused("websocket_port: 9000\nhttp_port: 9000\n"), "http_port");
  EXPECT_EQ(key_refused("page_rate_hz: 0\n"), "page_rate_hz");
  EXPECT_EQ(key_refused("page_rate_hz: 100\n"), "page_rate_hz");
  EXPECT_EQ(key_refused("png_compression: 12\n"), "png_compression");
  EXPECT_EQ(key_refused("depth_colours: {near_m: 5, far_m: 2}\n"), "far_m");
  EXPECT_EQ(key_refused("bind: 127.0.0.1\n"), "bind");
  EXPECT_EQ(key_refused("qos_profile: ''\n"), "qos_profile");
}
