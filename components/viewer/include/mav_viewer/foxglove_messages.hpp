#pragma once
// What the viewer sends Foxglove, in the `json` message encoding with Foxglove's own schemas
// (foxglove.CompressedImage, PoseInFrame, PosesInFrame, PointCloud, SceneUpdate), which the
// Image, 3D and Raw Messages panels of Foxglove show without any plugin, plus two small schemas
// of the project's own (mav.WindEstimate, mav.StageRates) for the Plot and Raw Messages panels.
// JSON rather than CDR: the client decodes it with nothing but JSON.parse, and `bytes` fields
// travel as base64 (the schema marks them contentEncoding base64, as Foxglove expects).
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mav::viewer::foxglove {

inline constexpr std::string_view kJsonEncoding = "json";
inline constexpr std::string_view kCompressedImageSchema = "foxglove.CompressedImage";
inline constexpr std::string_view kPoseInFrameSchema = "foxglove.PoseInFrame";
inline constexpr std::string_view kPosesInFrameSchema = "foxglove.PosesInFrame";
inline constexpr std::string_view kPointCloudSchema = "foxglove.PointCloud";
inline constexpr std::string_view kSceneUpdateSchema = "foxglove.SceneUpdate";
inline constexpr std::string_view kWindEstimateSchema = "mav.WindEstimate";
inline constexpr std::string_view kStageRatesSchema = "mav.StageRates";

/// The JSON Schema text advertised for one of the schema names above; throws
/// std::invalid_argument for another name.
std::string json_schema(std::string_view schema_name);

/// A pose: position in metres and rotation frame <- body as a unit quaternion (x, y, z, w).
struct Pose {
  std::array<double, 3> position_m{0.0, 0.0, 0.0};
  std::array<double, 4> orientation_xyzw{0.0, 0.0, 0.0, 1.0};
};

/// A quaternion for a rotation of `yaw_rad` about +z.
std::array<double, 4> yaw_quaternion_xyzw(double yaw_rad);

/// {"sec":..,"nsec":..} of an integer-ns stamp (negative stamps clamp to 0: Foxglove time is unsigned).
std::string time_json(std::int64_t t_ns);

/// foxglove.CompressedImage: `format` "jpeg" or "png", `data` the encoded image.
std::string compressed_image_json(std::int64_t t_ns, std::string_view frame_id, std::string_view format,
                                  std::span<const std::uint8_t> data);
/// foxglove.PoseInFrame.
std::string pose_in_frame_json(std::int64_t t_ns, std::string_view frame_id, const Pose& pose);
/// foxglove.PosesInFrame (a path: the 3D panel draws it as a line).
std::string poses_in_frame_json(std::int64_t t_ns, std::string_view frame_id, std::span<const Pose> poses);
/// foxglove.PointCloud of float32 x, y, z points (stride 12 bytes, little-endian), pose identity.
std::string point_cloud_json(std::int64_t t_ns, std::string_view frame_id, std::span<const float> xyz_m);

/// One line primitive of a scene entity: a strip through the points or a list of segments
/// (points taken in pairs), one colour (r, g, b, a in [0, 1]).
struct SceneLines {
  enum class Type { kStrip = 0, kLoop = 1, kList = 2 };
  Type type = Type::kStrip;
  double thickness_m = 0.05;
  std::array<double, 4> rgba{1.0, 1.0, 1.0, 1.0};
  std::vector<std::array<double, 3>> points_m;
};
/// foxglove.SceneUpdate with one entity `entity_id` made of `lines`, replacing the previous one
/// of that id (lifetime 0: until replaced).
std::string scene_update_json(std::int64_t t_ns, std::string_view frame_id, std::string_view entity_id,
                              std::span<const SceneLines> lines);

/// mav.WindEstimate: Eq. 9's bias vector as the controller estimates it.
struct WindView {
  std::int64_t t_ns = 0;
  std::array<double, 5> bias{};
  std::array<double, 5> error_variance{};
  std::uint32_t window_size = 0;
  bool applied = false;
};
std::string wind_estimate_json(const WindView& wind);

/// A pipeline stage's output as the viewer sees it arrive.
struct StageRate {
  std::string name;     ///< "camera", "vo pose", ...
  std::string topic;    ///< ROS 2 name, "/mav1/vo/pose"
  double rate_hz = 0.0;
  std::uint64_t count = 0;
  double age_s = -1.0;  ///< since the last sample; -1: none yet
};
/// A component as its heartbeats tell it.
struct ComponentView {
  std::string name;
  std::string state;  ///< running, degraded, stale, ...
  double cpu_percent = 0.0;
  double rss_mib = 0.0;
};
/// mav.StageRates; also the body of the live page's /live.json (with the page's own fields).
std::string stage_rates_json(std::int64_t t_ns, std::span<const StageRate> stages,
                             std::span<const ComponentView> components);

}  // namespace mav::viewer::foxglove
