#include "mav_viewer/foxglove_protocol.hpp"

#include <limits>
#include <nlohmann/json.hpp>

namespace mav::viewer::foxglove {

namespace {

using nlohmann::json;

void put_le(std::vector<std::uint8_t>& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(value >> (8 * i)));
}

std::uint32_t as_uint32(const json& j, const std::string& what) {
  if (!j.is_number_integer() && !j.is_number_unsigned()) {
    throw ProtocolError(what + " must be an integer, got " + j.dump());
  }
  const auto v = j.get<std::int64_t>();
  if (v < 0 || v > std::numeric_limits<std::uint32_t>::max()) {
    throw ProtocolError(what + " must be in [0, 4294967295], got " + std::to_string(v));
  }
  return static_cast<std::uint32_t>(v);
}

const json& member(const json& object, const char* key, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw ProtocolError(where + ": missing \"" + key + "\"");
  return *it;
}

}  // namespace

std::string server_info_json(std::string_view name, const std::vector<std::string>& capabilities,
                             std::string_view session_id) {
  json j = {{"op", "serverInfo"},
            {"name", std::string(name)},
            {"capabilities", capabilities},
            {"sessionId", std::string(session_id)}};
  return j.dump();
}

std::string advertise_json(std::span<const Channel> channels) {
  json list = json::array();
  for (const Channel& c : channels) {
    json e = {{"id", c.id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", c.schema_name},
              {"schema", c.schema}};
    if (!c.schema_encoding.empty()) e["schemaEncoding"] = c.schema_encoding;
    list.push_back(std::move(e));
  }
  return json{{"op", "advertise"}, {"channels", std::move(list)}}.dump();
}

std::string unadvertise_json(std::span<const std::uint32_t> channel_ids) {
  return json{{"op", "unadvertise"}, {"channelIds", std::vector<std::uint32_t>(channel_ids.begin(), channel_ids.end())}}
      .dump();
}

std::string status_json(StatusLevel level, std::string_view message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", std::string(message)}}.dump();
}

std::vector<std::uint8_t> message_data_frame(std::uint32_t subscription_id, std::uint64_t receive_t_ns,
                                             std::span<const std::uint8_t> payload) {
  std::vector<std::uint8_t> out;
  out.reserve(kMessageDataHeaderBytes + payload.size());
  out.push_back(kOpMessageData);
  put_le(out, subscription_id, 4);
  put_le(out, receive_t_ns, 8);
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

std::vector<std::uint8_t> message_data_frame(std::uint32_t subscription_id, std::uint64_t receive_t_ns,
                                             std::string_view payload) {
  return message_data_frame(subscription_id, receive_t_ns,
                            std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(payload.data()),
                                                          payload.size()));
}

std::string message_data_frame_string(std::uint32_t subscription_id, std::uint64_t receive_t_ns,
                                      std::string_view payload) {
  std::string out;
  out.reserve(kMessageDataHeaderBytes + payload.size());
  out.push_back(static_cast<char>(kOpMessageData));
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((subscription_id >> (8 * i)) & 0xff));
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((receive_t_ns >> (8 * i)) & 0xff));
  out.append(payload);
  return out;
}

ClientRequest parse_client_text(std::string_view text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw ProtocolError("client message is not JSON: " + std::string(text.substr(0, 80)));
  if (!j.is_object()) throw ProtocolError("client message must be a JSON object");
  const json& op = member(j, "op", "client message");
  if (!op.is_string()) throw ProtocolError("client message: \"op\" must be a string");
  ClientRequest r;
  r.op = op.get<std::string>();
  if (r.op == "subscribe") {
    r.kind = ClientRequest::Kind::kSubscribe;
    const json& subs = member(j, "subscriptions", "subscribe");
    if (!subs.is_array()) throw ProtocolError("subscribe: \"subscriptions\" must be an array");
    for (std::size_t i = 0; i < subs.size(); ++i) {
      const std::string where = "subscribe: subscriptions[" + std::to_string(i) + "]";
      if (!subs[i].is_object()) throw ProtocolError(where + " must be an object");
      r.subscriptions.push_back({as_uint32(member(subs[i], "id", where), where + ".id"),
                                 as_uint32(member(subs[i], "channelId", where), where + ".channelId")});
    }
  } else if (r.op == "unsubscribe") {
    r.kind = ClientRequest::Kind::kUnsubscribe;
    const json& ids = member(j, "subscriptionIds", "unsubscribe");
    if (!ids.is_array()) throw ProtocolError("unsubscribe: \"subscriptionIds\" must be an array");
    for (std::size_t i = 0; i < ids.size(); ++i) {
      r.unsubscribe_ids.push_back(as_uint32(ids[i], "unsubscribe: subscriptionIds[" + std::to_string(i) + "]"));
    }
  }
  return r;
}

}  // namespace mav::viewer::foxglove
