#include "mav_viewer/foxglove_messages.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "mav_viewer/base64.hpp"

namespace mav::viewer::foxglove {

namespace {

using nlohmann::json;

// --- JSON Schemas (only what the viewer fills; Foxglove reads the fields by name) -----------

json object_schema(json properties, std::string_view title = {}) {
  json s = {{"type", "object"}, {"properties", std::move(properties)}};
  if (!title.empty()) s["title"] = std::string(title);
  return s;
}
json number_schema() { return {{"type", "number"}}; }
json integer_schema() { return {{"type", "integer"}}; }
json string_schema() { return {{"type", "string"}}; }
json bytes_schema() { return {{"type", "string"}, {"contentEncoding", "base64"}}; }
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json time_schema() {
  return object_schema({{"sec", {{"type", "integer"}, {"minimum", 0}}},
                        {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
}
json vector3_schema() { return object_schema({{"x", number_schema()}, {"y", number_schema()}, {"z", number_schema()}}); }
json quaternion_schema() {
  return object_schema(
      {{"x", number_schema()}, {"y", number_schema()}, {"z", number_schema()}, {"w", number_schema()}});
}
json pose_schema() { return object_schema({{"position", vector3_schema()}, {"orientation", quaternion_schema()}}); }
json color_schema() {
  return object_schema({{"r", number_schema()}, {"g", number_schema()}, {"b", number_schema()}, {"a", number_schema()}});
}
json line_primitive_schema() {
  return object_schema({{"type", {{"type", "integer"}, {"enum", {0, 1, 2}}}},
                        {"pose", pose_schema()},
                        {"thickness", number_schema()},
                        {"scale_invariant", {{"type", "boolean"}}},
                        {"points", array_of(vector3_schema())},
                        {"color", color_schema()},
                        {"colors", array_of(color_schema())},
                        {"indices", array_of(integer_schema())}});
}

json schema_json(std::string_view name) {
  if (name == kCompressedImageSchema) {
    return object_schema({{"timestamp", time_schema()},
                          {"frame_id", string_schema()},
                          {"data", bytes_schema()},
                          {"format", string_schema()}},
                         name);
  }
  if (name == kPoseInFrameSchema) {
    return object_schema({{"timestamp", time_schema()}, {"frame_id", string_schema()}, {"pose", pose_schema()}}, name);
  }
  if (name == kPosesInFrameSchema) {
    return object_schema(
        {{"timestamp", time_schema()}, {"frame_id", string_schema()}, {"poses", array_of(pose_schema())}}, name);
  }
  if (name == kPointCloudSchema) {
    json field = object_schema({{"name", string_schema()},
                                {"offset", integer_schema()},
                                {"type", {{"type", "integer"}, {"enum", {0, 1, 2, 3, 4, 5, 6, 7, 8}}}}});
    return object_schema({{"timestamp", time_schema()},
                          {"frame_id", string_schema()},
                          {"pose", pose_schema()},
                          {"point_stride", integer_schema()},
                          {"fields", array_of(field)},
                          {"data", bytes_schema()}},
                         name);
  }
  if (name == kSceneUpdateSchema) {
    json empty_list = array_of(object_schema(json::object()));
    json entity = object_schema({{"timestamp", time_schema()},
                                 {"frame_id", string_schema()},
                                 {"id", string_schema()},
                                 {"lifetime", time_schema()},
                                 {"frame_locked", {{"type", "boolean"}}},
                                 {"metadata", empty_list},
                                 {"arrows", empty_list},
                                 {"cubes", empty_list},
                                 {"spheres", empty_list},
                                 {"cylinders", empty_list},
                                 {"lines", array_of(line_primitive_schema())},
                                 {"triangles", empty_list},
                                 {"texts", empty_list},
                                 {"models", empty_list}});
    json deletion = object_schema({{"timestamp", time_schema()}, {"type", integer_schema()}, {"id", string_schema()}});
    return object_schema({{"deletions", array_of(deletion)}, {"entities", array_of(entity)}}, name);
  }
  if (name == kWindEstimateSchema) {
    return object_schema({{"timestamp", time_schema()},
                          {"bias", array_of(number_schema())},
                          {"error_variance", array_of(number_schema())},
                          {"window_size", integer_schema()},
                          {"applied", {{"type", "boolean"}}}},
                         name);
  }
  if (name == kStageRatesSchema) {
    json stage = object_schema({{"name", string_schema()},
                                {"topic", string_schema()},
                                {"rate_hz", number_schema()},
                                {"count", integer_schema()},
                                {"age_s", number_schema()}});
    json component = object_schema({{"name", string_schema()},
                                    {"state", string_schema()},
                                    {"cpu_percent", number_schema()},
                                    {"rss_mib", number_schema()}});
    return object_schema(
        {{"timestamp", time_schema()}, {"stages", array_of(stage)}, {"components", array_of(component)}}, name);
  }
  throw std::invalid_argument("no JSON schema for '" + std::string(name) + "'");
}

// --- Writing ------------------------------------------------------------------------------

void append_number(std::string& out, double v) {
  if (!std::isfinite(v)) {  // JSON has no NaN/inf; Foxglove shows null as missing
    out += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_string(std::string& out, std::string_view s) { out += json(std::string(s)).dump(); }

void append_pose(std::string& out, const Pose& p) {
  out += "{\"position\":{\"x\":";
  append_number(out, p.position_m[0]);
  out += ",\"y\":";
  append_number(out, p.position_m[1]);
  out += ",\"z\":";
  append_number(out, p.position_m[2]);
  out += "},\"orientation\":{\"x\":";
  append_number(out, p.orientation_xyzw[0]);
  out += ",\"y\":";
  append_number(out, p.orientation_xyzw[1]);
  out += ",\"z\":";
  append_number(out, p.orientation_xyzw[2]);
  out += ",\"w\":";
  append_number(out, p.orientation_xyzw[3]);
  out += "}}";
}

void append_header(std::string& out, std::int64_t t_ns, std::string_view frame_id) {
  out += "{\"timestamp\":";
  out += time_json(t_ns);
  out += ",\"frame_id\":";
  append_string(out, frame_id);
}

json time_value(std::int64_t t_ns) {
  const std::int64_t t = t_ns < 0 ? 0 : t_ns;
  return {{"sec", t / 1'000'000'000}, {"nsec", t % 1'000'000'000}};
}

}  // namespace

std::string json_schema(std::string_view schema_name) { return schema_json(schema_name).dump(); }

std::array<double, 4> yaw_quaternion_xyzw(double yaw_rad) {
  return {0.0, 0.0, std::sin(0.5 * yaw_rad), std::cos(0.5 * yaw_rad)};
}

std::string time_json(std::int64_t t_ns) {
  const std::int64_t t = t_ns < 0 ? 0 : t_ns;
  return "{\"sec\":" + std::to_string(t / 1'000'000'000) + ",\"nsec\":" + std::to_string(t % 1'000'000'000) + "}";
}

std::string compressed_image_json(std::int64_t t_ns, std::string_view frame_id, std::string_view format,
                                  std::span<const std::uint8_t> data) {
  std::string out;
  out.reserve(96 + frame_id.size() + (data.size() + 2) / 3 * 4);
  append_header(out, t_ns, frame_id);
  out += ",\"format\":";
  append_string(out, format);
  out += ",\"data\":\"";
  append_base64(data, out);
  out += "\"}";
  return out;
}

std::string pose_in_frame_json(std::int64_t t_ns, std::string_view frame_id, const Pose& pose) {
  std::string out;
  append_header(out, t_ns, frame_id);
  out += ",\"pose\":";
  append_pose(out, pose);
  out += "}";
  return out;
}

std::string poses_in_frame_json(std::int64_t t_ns, std::string_view frame_id, std::span<const Pose> poses) {
  std::string out;
  append_header(out, t_ns, frame_id);
  out += ",\"poses\":[";
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (i > 0) out += ',';
    append_pose(out, poses[i]);
  }
  out += "]}";
  return out;
}

std::string point_cloud_json(std::int64_t t_ns, std::string_view frame_id, std::span<const float> xyz_m) {
  const std::size_t points = xyz_m.size() / 3;
  // Foxglove reads the packed data little-endian; so does every machine this project runs on.
  std::vector<std::uint8_t> bytes(points * 12);
  if (points > 0) std::memcpy(bytes.data(), xyz_m.data(), bytes.size());
  std::string out;
  out.reserve(256 + bytes.size() * 4 / 3);
  append_header(out, t_ns, frame_id);
  out += ",\"pose\":";
  append_pose(out, Pose{});
  out += ",\"point_stride\":12,\"fields\":[{\"name\":\"x\",\"offset\":0,\"type\":7},"
         "{\"name\":\"y\",\"offset\":4,\"type\":7},{\"name\":\"z\",\"offset\":8,\"type\":7}],\"data\":\"";
  append_base64(bytes, out);
  out += "\"}";
  return out;
}

std::string scene_update_json(std::int64_t t_ns, std::string_view frame_id, std::string_view entity_id,
                              std::span<const SceneLines> lines) {
  std::string out;
  out += "{\"deletions\":[],\"entities\":[";
  append_header(out, t_ns, frame_id);
  out += ",\"id\":";
  append_string(out, entity_id);
  out += ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,\"metadata\":[],\"arrows\":[],\"cubes\":[],"
         "\"spheres\":[],\"cylinders\":[],\"lines\":[";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const SceneLines& l = lines[i];
    if (i > 0) out += ',';
    out += "{\"type\":" + std::to_string(static_cast<int>(l.type)) + ",\"pose\":";
    append_pose(out, Pose{});
    out += ",\"thickness\":";
    append_number(out, l.thickness_m);
    out += ",\"scale_invariant\":false,\"points\":[";
    for (std::size_t k = 0; k < l.points_m.size(); ++k) {
      if (k > 0) out += ',';
      out += "{\"x\":";
      append_number(out, static_cast<float>(l.points_m[k][0]));
      out += ",\"y\":";
      append_number(out, static_cast<float>(l.points_m[k][1]));
      out += ",\"z\":";
      append_number(out, static_cast<float>(l.points_m[k][2]));
      out += '}';
    }
    out += "],\"color\":{\"r\":";
    append_number(out, l.rgba[0]);
    out += ",\"g\":";
    append_number(out, l.rgba[1]);
    out += ",\"b\":";
    append_number(out, l.rgba[2]);
    out += ",\"a\":";
    append_number(out, l.rgba[3]);
    out += "},\"colors\":[],\"indices\":[]}";
  }
  out += "],\"triangles\":[],\"texts\":[],\"models\":[]}]}";
  return out;
}

std::string wind_estimate_json(const WindView& wind) {
  json j = {{"timestamp", time_value(wind.t_ns)},
            {"bias", wind.bias},
            {"error_variance", wind.error_variance},
            {"window_size", wind.window_size},
            {"applied", wind.applied}};
  return j.dump();
}

std::string stage_rates_json(std::int64_t t_ns, std::span<const StageRate> stages,
                             std::span<const ComponentView> components) {
  json s = json::array();
  for (const StageRate& r : stages) {
    s.push_back({{"name", r.name}, {"topic", r.topic}, {"rate_hz", r.rate_hz}, {"count", r.count}, {"age_s", r.age_s}});
  }
  json c = json::array();
  for (const ComponentView& v : components) {
    c.push_back({{"name", v.name}, {"state", v.state}, {"cpu_percent", v.cpu_percent}, {"rss_mib", v.rss_mib}});
  }
  return json{{"timestamp", time_value(t_ns)}, {"stages", std::move(s)}, {"components", std::move(c)}}.dump();
}

}  // namespace mav::viewer::foxglove
