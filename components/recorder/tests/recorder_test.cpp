// The recorder's pure part: which topics the patterns select, the refusal text, the options.
#include <gtest/gtest.h>

#include "mav_recorder/recorder_options.hpp"
#include "mav_recorder/topic_patterns.hpp"

namespace {

using namespace mav::recorder;

TEST(TopicPatterns, MatchTheRosOrTheDdsName) {
  EXPECT_EQ(ros_topic_name("rt/mav1/imu"), "/mav1/imu");
  EXPECT_EQ(ros_topic_name("plain"), "plain");
  EXPECT_TRUE(topic_selected({}, "rt/mav1/imu"));
  EXPECT_TRUE(topic_selected({"/mav1/*"}, "rt/mav1/imu"));
  EXPECT_TRUE(topic_selected({"rt/mav1/imu"}, "rt/mav1/imu"));
  EXPECT_FALSE(topic_selected({"/mav1/camera/*"}, "rt/mav1/imu"));
  // fnmatch without FNM_PATHNAME: * crosses '/', as users of ros2 bag's regex expect.
  EXPECT_TRUE(topic_selected({"/mav1/*"}, "rt/mav1/camera/front/image_raw"));
  EXPECT_TRUE(topic_selected({"/x", "/mav1/ca?era/*"}, "rt/mav1/camera/front/image_raw"));
}

TEST(TopicPatterns, UnmatchedPatternsAreListedWithTheTopicsPresent) {
  const std::vector<std::string> topics = {"rt/mav1/state", "rt/mav1/imu"};
  const auto unmatched = unmatched_patterns({"/mav1/imu", "/nope/*", "/x"}, topics);
  ASSERT_EQ(unmatched, (std::vector<std::string>{"/nope/*", "/x"}));
  EXPECT_EQ(describe_unmatched(unmatched, topics),
            "patterns '/nope/*', '/x' match no topic; topics present: /mav1/imu /mav1/state");
  EXPECT_EQ(describe_unmatched({"/a"}, {}), "pattern '/a' matches no topic; no topics present");
}

TEST(RecorderOptions, ReadsValidatesAndNamesTheKey) {
  const auto node = mav::config::Node::from_string("out: /tmp/f.mcap\ntopics: ['/mav1/*']\ncompression: lz4\n", "r.yaml");
  const RecorderOptions o = RecorderOptions::from_config(node);
  EXPECT_EQ(o.out_path, "/tmp/f.mcap");
  EXPECT_EQ(o.topics, (std::vector<std::string>{"/mav1/*"}));
  EXPECT_EQ(o.compression, "lz4");
  const auto error_of = [](const std::string& yaml) {
    try {
      RecorderOptions::from_config(mav::config::Node::from_string(yaml, "r.yaml"));
    } catch (const mav::config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of("out: f.mcap\ncompression: gzip\n").find("compression"), std::string::npos);
  EXPECT_NE(error_of("out: f.mcap\nflush_period_s: 0\n").find("flush_period_s"), std::string::npos);
  EXPECT_NE(error_of("topics: []\n").find("out"), std::string::npos);
  EXPECT_NE(error_of("out: f.mcap\nbogus: 1\n").find("bogus"), std::string::npos);
  RecorderOptions empty;
  EXPECT_THROW(empty.validate(), mav::config::ConfigError);
}

}  // namespace
