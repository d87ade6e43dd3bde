// Foxglove's JSON messages and the base64 of their bytes fields, with known answers.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstring>

#include "mav_viewer/base64.hpp"
#include "mav_viewer/foxglove_messages.hpp"

namespace fg = mav::viewer::foxglove;
using nlohmann::json;

namespace {
std::vector<std::uint8_t> bytes(std::string_view s) { return {s.begin(), s.end()}; }
}  // namespace

TEST(Base64, Rfc4648TestVectors) {
  EXPECT_EQ(mav::viewer::base64(bytes("")), "");
  EXPECT_EQ(mav::viewer::base64(bytes("f")), "Zg==");
  EXPECT_EQ(mav::viewer::base64(bytes("fo")), "Zm8=");
  EXPECT_EQ(mav::viewer::base64(bytes("foo")), "Zm9v");
  EXPECT_EQ(mav::viewer::base64(bytes("foob")), "Zm9vYg==");
  EXPECT_EQ(mav::viewer::base64(bytes("fooba")), "Zm9vYmE=");
  EXPECT_EQ(mav::viewer::base64(bytes("foobar")), "Zm9vYmFy");
  EXPECT_EQ(mav::viewer::base64(std::vector<std::uint8_t>{0xff, 0xfe, 0x00}), "//4A");
}

TEST(FoxgloveMessages, TimeSplitsNanosecondsAndClampsNegative) {
  EXPECT_EQ(fg::time_json(1'500'000'001), R"({"sec":1,"nsec":500000001})");
  EXPECT_EQ(fg::time_json(-5), R"({"sec":0,"nsec":0})");
}

TEST(FoxgloveMessages, CompressedImageCarriesTheBytesAsBase64) {
  const auto j = json::parse(fg::compressed_image_json(2'000'000'003, "cam_front", "jpeg", bytes("foobar")));
  EXPECT_EQ(j["timestamp"]["sec"], 2);
  EXPECT_EQ(j["timestamp"]["nsec"], 3);
  EXPECT_EQ(j["frame_id"], "cam_front");
  EXPECT_EQ(j["format"], "jpeg");
  EXPECT_EQ(j["data"], "Zm9vYmFy");
}

TEST(FoxgloveMessages, PoseInFrameExactText) {
  fg::Pose p;
  p.position_m = {1.0, -2.5, 0.25};
  p.orientation_xyzw = {0.0, 0.0, 0.0, 1.0};
  EXPECT_EQ(fg::pose_in_frame_json(1'000'000'000, "world", p),
            R"({"timestamp":{"sec":1,"nsec":0},"frame_id":"world","pose":{"position":{"x":1,"y":-2.5,"z":0.25},)"
            R"("orientation":{"x":0,"y":0,"z":0,"w":1}}})");
  const auto q = fg::yaw_quaternion_xyzw(M_PI / 2.0);
  EXPECT_NEAR(q[2], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-15);
  const std::vector<fg::Pose> path = {p, p};
  const auto j = json::parse(fg::poses_in_frame_json(0, "world", path));
  ASSERT_EQ(j["poses"].size(), 2u);
  EXPECT_EQ(j["poses"][1]["position"]["y"], -2.5);
}

TEST(FoxgloveMessages, PointCloudPacksFloat32XyzLittleEndian) {
  const std::vector<float> xyz = {1.0f, 0.0f, 0.0f};  // 1.0f = 0x3f800000: bytes 00 00 80 3f
  const auto j = json::parse(fg::point_cloud_json(0, "world", xyz));
  EXPECT_EQ(j["data"], "AACAPwAAAAAAAAAA");
  EXPECT_EQ(j["point_stride"], 12);
  ASSERT_EQ(j["fields"].size(), 3u);
  EXPECT_EQ(j["fields"][2]["name"], "z");
  EXPECT_EQ(j["fields"][2]["offset"], 8);
  EXPECT_EQ(j["fields"][2]["type"], 7);  // FLOAT32
  EXPECT_EQ(j["pose"]["orientation"]["w"], 1);
  EXPECT_EQ(json::parse(fg::point_cloud_json(0, "world", {}))["data"], "");
}

TEST(FoxgloveMessages, SceneUpdateHasOneEntityWithTheLines) {
  fg::SceneLines a;
  a.type = fg::SceneLines::Type::kList;
  a.rgba = {0.5, 0.5, 0.5, 1.0};
  a.points_m = {{0, 0, 1}, {1, 0, 1}};
  fg::SceneLines b;
  b.points_m = {{0, 0, 1}, {0, 1, 1}, {0, 2, 1}};
  const std::vector<fg::SceneLines> lines = {a, b};
  const auto j = json::parse(fg::scene_update_json(5, "world", "library", lines));
  ASSERT_EQ(j["entities"].size(), 1u);
  const auto& e = j["entities"][0];
  EXPECT_EQ(e["id"], "library");
  EXPECT_EQ(e["frame_id"], "world");
  ASSERT_EQ(e["lines"].size(), 2u);
  EXPECT_EQ(e["lines"][0]["type"], 2);
  EXPECT_EQ(e["lines"][1]["type"], 0);
  EXPECT_EQ(e["lines"][1]["points"].size(), 3u);
  EXPECT_EQ(e["lines"][1]["points"][2]["y"], 2);
  EXPECT_TRUE(j["deletions"].empty());
}

TEST(FoxgloveMessages, WindAndRates) {
  fg::WindView w;
  w.t_ns = 3;
  w.bias = {0.1, 0.2, 0.3, 0.4, 0.0};
  w.window_size = 50;
  w.applied = true;
  const auto wj = json::parse(fg::wind_estimate_json(w));
  EXPECT_EQ(wj["bias"][2], 0.3);
  EXPECT_EQ(wj["window_size"], 50);
  EXPECT_TRUE(wj["applied"].get<bool>());
  const std::vector<fg::StageRate> stages = {{"camera", "/mav1/camera", 15.0, 30, 0.01}};
  const std::vector<fg::ComponentView> comps = {{"planner", "running", 12.5, 40.0}};
  const auto rj = json::parse(fg::stage_rates_json(0, stages, comps));
  EXPECT_EQ(rj["stages"][0]["rate_hz"], 15.0);
  EXPECT_EQ(rj["components"][0]["name"], "planner");
}

TEST(FoxgloveMessages, EverySchemaIsAJsonSchemaNamedAfterItself) {
  for (std::string_view name : {fg::kCompressedImageSchema, fg::kPoseInFrameSchema, fg::kPosesInFrameSchema,
                                fg::kPointCloudSchema, fg::kSceneUpdateSchema, fg::kWindEstimateSchema,
                                fg::kStageRatesSchema}) {
    const auto j = json::parse(fg::json_schema(name));
    EXPECT_EQ(j["title"], std::string(name));
    EXPECT_EQ(j["type"], "object");
    EXPECT_TRUE(j["properties"].contains("timestamp") || name == fg::kSceneUpdateSchema) << name;
  }
  EXPECT_EQ(json::parse(fg::json_schema(fg::kCompressedImageSchema))["properties"]["data"]["contentEncoding"],
            "base64");
  EXPECT_THROW(fg::json_schema("foxglove.Nope"), std::invalid_argument);
}
