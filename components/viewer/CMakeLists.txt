# viewer: the live view on the base station (issue 10). mav_viewer_core is pure (no DDS, no
# sockets): the Foxglove WebSocket protocol (framing, channel table, subscriptions), the Foxglove
# JSON messages and schemas, the decimator, the inverted-jet depth image, the top-down map and the
# live page. mav_viewer_net wraps Debian's websocketpp (standalone Asio) and cpp-httplib; it is
# compiled as C++17 because websocketpp 0.8 is not valid C++20. mav_viewer is the thin node.
mav_add_library(mav_viewer_core
  SOURCES
    src/base64.cpp
    src/foxglove_protocol.cpp
    src/foxglove_session.cpp
    src/foxglove_messages.cpp
    src/depth_view.cpp
    src/top_down_map.cpp
    src/live_page.cpp
    src/viewer_options.cpp
  DEPS mav_config mav_sensors_core mav_planner_core nlohmann_json::nlohmann_json opencv_core opencv_imgproc
       opencv_imgcodecs)

if(MAV_BUILD_TESTS)
  mav_add_test(viewer_core_test
    SOURCES tests/foxglove_protocol_test.cpp tests/foxglove_messages_test.cpp tests/decimator_test.cpp
            tests/depth_view_test.cpp tests/top_down_map_test.cpp tests/viewer_options_test.cpp
    DEPS mav_viewer_core nlohmann_json::nlohmann_json LABELS unit TIMEOUT 30)
endif()

# The servers need Debian's libwebsocketpp-dev, libasio-dev and libcpp-httplib-dev
# (deploy/setup.sh installs them); without them the node is left out, the core still builds.
find_package(websocketpp CONFIG QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CPP_HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
endif()
find_path(ASIO_INCLUDE_DIR asio.hpp)
if(NOT websocketpp_FOUND OR NOT CPP_HTTPLIB_FOUND OR NOT ASIO_INCLUDE_DIR)
  message(STATUS "viewer: mav_viewer not built (needs libwebsocketpp-dev, libasio-dev, libcpp-httplib-dev: "
                 "run deploy/setup.sh)")
  return()
endif()

add_library(mav_viewer_net STATIC net/websocket_server.cpp net/http_server.cpp)
target_include_directories(mav_viewer_net PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/net/include)
target_include_directories(mav_viewer_net SYSTEM PRIVATE ${ASIO_INCLUDE_DIR})
target_compile_definitions(mav_viewer_net PRIVATE ASIO_STANDALONE)
target_link_libraries(mav_viewer_net PRIVATE websocketpp::websocketpp PkgConfig::CPP_HTTPLIB Threads::Threads)
set_target_properties(mav_viewer_net PROPERTIES CXX_STANDARD 17 POSITION_INDEPENDENT_CODE ON)

mav_add_component(viewer SOURCES node/viewer_node.cpp node/live_view.cpp
                  DEPS mav_viewer_core mav_viewer_net mav_monitor_core mav_files mav_msgconv)
target_include_directories(mav_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/node)

if(MAV_BUILD_TESTS)
  # The servers on loopback with a plain socket client: handshake, subprotocol, drop policy.
  mav_add_test(viewer_net_test SOURCES tests/net_test.cpp DEPS mav_viewer_net mav_viewer_core LABELS unit TIMEOUT 30)
endif()
