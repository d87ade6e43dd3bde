// The flight report's pure parts: the campaign file and its pooling (Fig. 9), the Fig. 6 example
// frames, the HTML page.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "campaign.hpp"
#include "flight_frames.hpp"
#include "flight_report.hpp"
#include "mav_config/config.hpp"

namespace mav::tools {
namespace {

std::string temp_dir(const std::string& name) {
  const std::string d = (std::filesystem::temp_directory_path() / ("mav_reports_test_" + name)).string();
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

std::string write(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(CampaignSpec, LoadsDensitiesModesSeedsAndRefusesTooLittleDistance) {
  const std::string d = temp_dir("spec");
  write(d + "/m.yaml", "world: x\n");
  const std::string ok = write(d + "/c.yaml",
                               "densities: {low: m.yaml, high: " + d + "/m.yaml}\nmodes: [multi, oracle]\n"
                               "seeds: [5, 6, 7]\ndistance_per_flight_m: 400\nmin_distance_per_cell_m: 1000\n");
  const CampaignSpec c = CampaignSpec::load(ok, d);
  ASSERT_EQ(c.densities.size(), 2u);
  EXPECT_EQ(c.densities[0].name, "low");
  EXPECT_EQ(c.densities[0].mission, d + "/m.yaml");  // relative to the source folder
  EXPECT_EQ(c.modes, (std::vector<std::string>{"multi", "oracle"}));
  EXPECT_EQ(c.seeds, (std::vector<int>{5, 6, 7}));
  EXPECT_FALSE(c.speed_mps);
  EXPECT_TRUE(c.lockstep);  // the default: flights that do not depend on the machine's load
  EXPECT_FALSE(CampaignSpec::load(write(d + "/rt.yaml", "densities: {low: m.yaml}\nseeds: [1, 2, 3]\ntiming: realtime\n"), d)
                   .lockstep);

  const auto error_of = [&](const std::string& text) -> std::string {
    try {
      CampaignSpec::load(write(d + "/bad.yaml", text), d);
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of("densities: {low: m.yaml}\nseeds: [1]\n").find("seeds"), std::string::npos);  // 350 m < 1 km
  EXPECT_NE(error_of("densities: {low: m.yaml}\nseeds: [1, 2, 3]\nmodes: [fast]\n").find("fast"), std::string::npos);
  EXPECT_NE(error_of("densities: {low: nowhere.yaml}\nseeds: [1, 2, 3]\n").find("nowhere.yaml"), std::string::npos);
  EXPECT_NE(error_of("densities: {low: m.yaml}\nseeds: [1, x, 3]\n").find("got x"), std::string::npos);
  EXPECT_NE(error_of("densities: {low: m.yaml}\nseeds: [1, 2, 3]\nspeed: 2\n").find("speed"), std::string::npos);
  EXPECT_NE(error_of("seeds: [1, 2, 3]\n").find("densities"), std::string::npos);
  EXPECT_NE(error_of("densities: {low: m.yaml}\nseeds: [1, 2, 3]\ntiming: fast\n").find("timing"), std::string::npos);
}

TEST(CampaignPool, DistancePerInterventionPooledWithPoissonError) {
  const std::vector<nlohmann::json> flights = {
      {{"autonomous_distance_m", 350.0}, {"interventions", 1}, {"contacts", 0}, {"distance_m", 352.0}, {"sim_time_s", 250.0}},
      {{"autonomous_distance_m", 350.0}, {"interventions", 0}, {"contacts", 1}, {"distance_m", 350.0}, {"sim_time_s", 230.0}},
      {{"autonomous_distance_m", 300.0}, {"interventions", 3}, {"contacts", 0}, {"distance_m", 310.0}, {"sim_time_s", 240.0}}};
  const CampaignCell c = pool_cell("high", "multi", flights, 1000.0);
  EXPECT_EQ(c.flights, 3u);
  EXPECT_DOUBLE_EQ(c.autonomous_m, 1000.0);
  EXPECT_EQ(c.interventions, 4u);
  EXPECT_EQ(c.contacts, 1u);
  EXPECT_DOUBLE_EQ(c.distance_per_intervention_m, 250.0);  // pooled, not the mean of per-flight ratios
  EXPECT_DOUBLE_EQ(c.standard_error_m, 125.0);             // 250 / sqrt(4)
  EXPECT_FALSE(c.lower_bound);
  EXPECT_FALSE(c.short_of_minimum);
  EXPECT_NEAR(c.mean_speed_mps, 1012.0 / 720.0, 1e-12);

  const CampaignCell none = pool_cell("low", "oracle", {flights[1]}, 1000.0);
  EXPECT_TRUE(none.lower_bound);  // no intervention: the distance is a lower bound
  EXPECT_DOUBLE_EQ(none.distance_per_intervention_m, 350.0);
  EXPECT_DOUBLE_EQ(none.standard_error_m, 0.0);
  EXPECT_TRUE(none.short_of_minimum);
}

/// A 64 x 48 scene: true depth 4 m on the left half, 8 m on the right; the estimate is 10 %
/// too far everywhere it exists (the top rows have none).
struct Scene {
  static constexpr int kW = 64, kH = 48;
  std::vector<unsigned char> jpeg;
  cv::Mat truth = cv::Mat(kH, kW, CV_32FC1);
  std::vector<float> inv_depth = std::vector<float>(kW * kH, 0.0f);
  Scene() {
    cv::Mat image(kH, kW, CV_8UC1, cv::Scalar(128));
    cv::imencode(".jpg", image, jpeg);
    for (int r = 0; r < kH; ++r) {
      for (int c = 0; c < kW; ++c) {
        const float d = c < kW / 2 ? 4.0f : 8.0f;
        truth.at<float>(r, c) = d;
        if (r >= 8) inv_depth[r * kW + c] = 1.0f / (1.1f * d);
      }
    }
  }
};

TEST(FlightFrames, ComposesImageEstimateAndTruthOfTheKeyframeWhenDue) {
  FlightFramesOptions o;
  o.first_s = 1.0;
  o.interval_s = 2.0;
  o.max_frames = 2;
  FlightFrames frames(o);
  const Scene s;
  const std::int64_t s_ns = 1'000'000'000;
  for (std::int64_t t = 0; t <= 6 * s_ns; t += s_ns / 2) {
    frames.on_jpeg(t, s.jpeg);
    frames.on_true_depth(t, s.truth);
    frames.on_depth_map(t, Scene::kW, Scene::kH, s.inv_depth.data());
  }
  ASSERT_EQ(frames.frames().size(), 2u);  // at 1 s, then 3 s; then the maximum
  EXPECT_TRUE(frames.done());
  EXPECT_FALSE(frames.wants(7 * s_ns));  // all taken: nothing more is copied
  FlightFramesOptions few = o;
  few.history = 15;  // 1 s of 15 Hz frames before a due time
  FlightFrames gated(few);
  EXPECT_TRUE(gated.wants(0));  // before the first depth map the due time is unknown
  gated.on_depth_map(0, Scene::kW, Scene::kH, s.inv_depth.data());  // first due at 1 s
  EXPECT_FALSE(gated.wants(-s_ns / 2));
  EXPECT_TRUE(gated.wants(s_ns / 2));
  EXPECT_EQ(frames.frames()[0].t_ns, 1 * s_ns);
  EXPECT_EQ(frames.frames()[1].t_ns, 3 * s_ns);
  const FlightFrame& f = frames.frames()[0];
  EXPECT_EQ(f.valid_pixels, static_cast<std::size_t>(Scene::kW * (Scene::kH - 8)));
  EXPECT_NEAR(f.median_abs_rel_error, 0.1, 1e-5);
  EXPECT_EQ(f.composite_bgr.cols, 3 * Scene::kW / 2);  // three half-size panels side by side
  EXPECT_EQ(f.composite_bgr.rows, Scene::kH / 2);
  EXPECT_EQ(f.composite_bgr.type(), CV_8UC3);
}

TEST(FlightFrames, WaitsForAKeyframeWhoseImageAndTruthAreHeld) {
  FlightFramesOptions o;
  o.first_s = 0.0;
  FlightFrames frames(o);
  const Scene s;
  frames.on_jpeg(100, s.jpeg);
  EXPECT_FALSE(frames.on_depth_map(100, Scene::kW, Scene::kH, s.inv_depth.data()));  // no true depth of it
  frames.on_true_depth(200, s.truth);
  frames.on_jpeg(200, s.jpeg);
  EXPECT_FALSE(frames.on_depth_map(150, Scene::kW, Scene::kH, s.inv_depth.data()));  // keyframe never seen
  EXPECT_TRUE(frames.on_depth_map(200, Scene::kW, Scene::kH, s.inv_depth.data()));
  frames.on_jpeg(300, {1, 2, 3});  // not a JPEG
  frames.on_true_depth(300, s.truth);
  FlightFramesOptions again = o;
  FlightFrames other(again);
  other.on_jpeg(300, {1, 2, 3});
  other.on_true_depth(300, s.truth);
  EXPECT_FALSE(other.on_depth_map(300, Scene::kW, Scene::kH, s.inv_depth.data()));
}

TEST(FlightReport, PageHasEverySectionAndEscapesText) {
  const std::string d = temp_dir("page");
  nlohmann::ordered_json j{{"mission", "config/missions/<demo>.yaml"}, {"mode", "multi"}, {"seed", 7},
                           {"end", "distance reached"}, {"autonomous_distance_m", 60.0}, {"interventions", 1},
                           {"distance_per_intervention_m", 60.0}, {"contacts", 0}};
  j["intervention_events"] = {{{"t_s", 12.5}, {"x_m", 18.0}, {"y_m", -1.0}, {"speed_mps", 1.4},
                               {"reason", "time_to_contact"}, {"autonomous_since_previous_m", 18.2}}};
  j["frames"] = {{{"file", "frames/frame_00.png"}, {"t_s", 8.0}, {"valid_pixels", 5000}, {"median_abs_rel_error", 0.08}}};
  j["pipeline"] = {{"realtime_factor", 1.0}, {"camera_frames", 900}, {"vo_dropped_fraction", 0.01},
                   {"stages", {{{"name", "camera"}, {"frames", 900}, {"reached_fraction", 1.0}, {"rate_hz", 15.0},
                                {"p50_ms", 12.0}, {"p95_ms", 20.0}, {"p99_ms", 25.0}, {"max_ms", 30.0},
                                {"step_p50_ms", nullptr}, {"step_p95_ms", nullptr}}}}};
  j["components"] = {{"direct_vo", {{"state", "running"}, {"mean_cpu_percent", 30.0}, {"max_cpu_percent", 41.0},
                                    {"peak_rss_mb", 120.0}}}};
  const std::string page = write_flight_report(d, j);
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* s : {"Distance per intervention", "topdown.png", "time_to_contact", "frames/frame_00.png",
                        "latency.png", "resources.png", "direct_vo", "&lt;demo&gt;"}) {
    EXPECT_NE(html.find(s), std::string::npos) << s;
  }
  EXPECT_EQ(html.find("<demo>"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(d + "/latency.png"));
  EXPECT_TRUE(std::filesystem::exists(d + "/resources.png"));
  EXPECT_FALSE(std::filesystem::exists(d + "/report.html.tmp"));
  EXPECT_EQ(html_escape("a<b>&\"'"), "a&lt;b&gt;&amp;&quot;&#39;");
}

}  // namespace
}  // namespace mav::tools
