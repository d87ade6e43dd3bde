# recorder: topics of the domain into MCAP files (issue 10). The pure part (topic patterns,
# options) is mav_recorder_core; TopicRecorder (DDS + MCAP) is shared by the mav_recorder
# component and the `mav record` tool.
mav_add_library(mav_recorder_core
  SOURCES src/topic_patterns.cpp src/recorder_options.cpp
  DEPS mav_config)

add_library(mav_topic_recorder STATIC node/topic_recorder.cpp)
target_include_directories(mav_topic_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(mav_topic_recorder PUBLIC mav_recorder_core mav_runtime mav_introspection mav_mcap
                      nlohmann_json::nlohmann_json)

mav_add_component(recorder SOURCES node/recorder_node.cpp DEPS mav_topic_recorder)

if(MAV_BUILD_TESTS)
  mav_add_test(recorder_test SOURCES tests/recorder_test.cpp DEPS mav_recorder_core LABELS unit TIMEOUT 30)
endif()

if(MAV_BUILD_TESTS)
  # The component under SIGTERM/SIGINT (issue 9): stop() reached, the MCAP closed with its summary.
  mav_add_test(recorder_signal_test SOURCES tests/recorder_signal_test.cpp DEPS mav_mcap mav_test_support
               LABELS integration TIMEOUT 120)
  add_dependencies(recorder_signal_test mav_recorder)
endif()
