#include "mav_viewer/foxglove_session.hpp"

#include <stdexcept>

namespace mav::viewer::foxglove {

FoxgloveSession::FoxgloveSession(std::string server_name, std::string session_id)
    : server_name_(std::move(server_name)), session_id_(std::move(session_id)) {}

std::uint32_t FoxgloveSession::add_channel(std::string topic, std::string encoding, std::string schema_name,
                                           std::string schema, std::string schema_encoding) {
  if (topic.empty()) throw std::invalid_argument("foxglove channel: empty topic");
  if (channel_id(topic)) throw std::invalid_argument("foxglove channel: topic '" + topic + "' declared twice");
  Channel c;
  c.id = static_cast<std::uint32_t>(channels_.size() + 1);
  c.topic = std::move(topic);
  c.encoding = std::move(encoding);
  c.schema_name = std::move(schema_name);
  c.schema = std::move(schema);
  c.schema_encoding = std::move(schema_encoding);
  channels_.push_back(std::move(c));
  advertised_.push_back(false);
  generation_.push_back(0);
  return channels_.back().id;
}

const Channel* FoxgloveSession::channel(std::uint32_t id) const {
  if (id == 0 || id > channels_.size()) return nullptr;
  return &channels_[id - 1];
}

std::optional<std::uint32_t> FoxgloveSession::channel_id(std::string_view topic) const {
  for (const Channel& c : channels_) {
    if (c.topic == topic) return c.id;
  }
  return std::nullopt;
}

bool FoxgloveSession::advertised(std::uint32_t id) const { return channel(id) != nullptr && advertised_[id - 1]; }

std::vector<TextOut> FoxgloveSession::advertise(std::uint32_t id) {
  if (channel(id) == nullptr) throw std::out_of_range("foxglove channel id " + std::to_string(id) + " unknown");
  if (advertised_[id - 1]) return {};
  advertised_[id - 1] = true;
  const std::string text = advertise_json(std::span<const Channel>(&channels_[id - 1], 1));
  std::vector<TextOut> out;
  for (const auto& [client, state] : clients_) out.push_back({client, text});
  return out;
}

std::vector<TextOut> FoxgloveSession::open(ClientId client) {
  clients_[client] = Client{};
  std::vector<TextOut> out;
  out.push_back({client, server_info_json(server_name_, {}, session_id_)});
  std::vector<Channel> live;
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (advertised_[i]) live.push_back(channels_[i]);
  }
  // The spec: at least one advertise on connection, even if it lists no channel yet.
  out.push_back({client, advertise_json(live)});
  return out;
}

void FoxgloveSession::close(ClientId client) { clients_.erase(client); }

std::vector<TextOut> FoxgloveSession::receive_text(ClientId client, std::string_view text) {
  const auto it = clients_.find(client);
  if (it == clients_.end()) return {};
  std::vector<TextOut> out;
  auto warn = [&](const std::string& message) { out.push_back({client, status_json(StatusLevel::kWarning, message)}); };
  ClientRequest request;
  try {
    request = parse_client_text(text);
  } catch (const ProtocolError& e) {
    out.push_back({client, status_json(StatusLevel::kError, e.what())});
    return out;
  }
  auto& subs = it->second.channel_of_subscription;
  switch (request.kind) {
    case ClientRequest::Kind::kSubscribe:
      for (const SubscriptionRequest& s : request.subscriptions) {
        if (!advertised(s.channel_id)) {
          warn("subscribe: channel " + std::to_string(s.channel_id) + " is not advertised");
        } else if (subs.count(s.id) != 0) {
          warn("subscribe: subscription id " + std::to_string(s.id) + " is already in use");
        } else {
          bool already = false;
          for (const auto& [sub, ch] : subs) already = already || ch == s.channel_id;
          if (already) {
            warn("subscribe: already subscribed to channel " + std::to_string(s.channel_id));
          } else {
            subs[s.id] = s.channel_id;
            ++generation_[s.channel_id - 1];
          }
        }
      }
      break;
    case ClientRequest::Kind::kUnsubscribe:
      for (std::uint32_t id : request.unsubscribe_ids) {
        if (subs.erase(id) == 0) warn("unsubscribe: no subscription " + std::to_string(id));
      }
      break;
    case ClientRequest::Kind::kUnsupported:
      warn("operation '" + request.op + "' is not supported by this server");
      break;
  }
  return out;
}

std::vector<TextOut> FoxgloveSession::receive_binary(ClientId client) {
  if (clients_.count(client) == 0) return {};
  return {{client, status_json(StatusLevel::kWarning, "binary client messages are not supported (no clientPublish)")}};
}

std::vector<Delivery> FoxgloveSession::subscribers(std::uint32_t channel_id) const {
  std::vector<Delivery> out;
  for (const auto& [client, state] : clients_) {
    for (const auto& [sub, ch] : state.channel_of_subscription) {
      if (ch == channel_id) out.push_back({client, sub});
    }
  }
  return out;
}

bool FoxgloveSession::has_subscribers(std::uint32_t channel_id) const {
  for (const auto& [client, state] : clients_) {
    for (const auto& [sub, ch] : state.channel_of_subscription) {
      if (ch == channel_id) return true;
    }
  }
  return false;
}

std::uint64_t FoxgloveSession::subscribe_generation(std::uint32_t channel_id) const {
  const Channel* c = channel(channel_id);
  return c ? generation_[channel_id - 1] : 0;
}

}  // namespace mav::viewer::foxglove
