#pragma once
// The Foxglove protocol state of one server: the channel table (topic, encoding, schemaName,
// schema) and every connected client's subscriptions. Pure: it consumes what clients send and
// returns what must go out, so a test drives it without a socket. Not thread-safe (the node
// holds it under one mutex).
//
// Channels are declared up front and advertised when their first sample arrives (advertise()),
// so Foxglove lists only topics that carry data on this system (no ground truth on a real
// airframe, for instance), to clients connected then and to every later one.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mav_viewer/foxglove_protocol.hpp"

namespace mav::viewer::foxglove {

using ClientId = std::uint64_t;

/// One text message for one client (serverInfo, advertise, status).
struct TextOut {
  ClientId client = 0;
  std::string text;
};

/// Where one channel's sample goes: a client and the subscription id it chose.
struct Delivery {
  ClientId client = 0;
  std::uint32_t subscription_id = 0;
};

class FoxgloveSession {
 public:
  /// `server_name` and `session_id` go into every serverInfo.
  FoxgloveSession(std::string server_name, std::string session_id);

  /// Declares a channel (not yet advertised) and returns its id (1, 2, ... in call order).
  /// Throws std::invalid_argument for an empty topic or a topic declared twice.
  std::uint32_t add_channel(std::string topic, std::string encoding, std::string schema_name, std::string schema,
                            std::string schema_encoding = "");
  const std::vector<Channel>& channels() const { return channels_; }
  const Channel* channel(std::uint32_t id) const;
  std::optional<std::uint32_t> channel_id(std::string_view topic) const;
  bool advertised(std::uint32_t channel_id) const;

  /// Marks the channel advertised; the advertise message for every open client (nothing when it
  /// already was). Throws std::out_of_range for an unknown id.
  std::vector<TextOut> advertise(std::uint32_t channel_id);

  /// A client connected: its serverInfo, then one advertise of the channels advertised so far.
  std::vector<TextOut> open(ClientId client);
  /// The client is gone with all its subscriptions.
  void close(ClientId client);
  /// A text message from a client: subscriptions are added or removed; a bad request (malformed,
  /// an unknown or not advertised channel, an id in use, an unsupported op) is answered with a
  /// status message naming it, and the connection goes on.
  std::vector<TextOut> receive_text(ClientId client, std::string_view text);
  /// A binary message from a client: this server declares no clientPublish capability.
  std::vector<TextOut> receive_binary(ClientId client);

  /// Every (client, subscription id) subscribed to the channel, by client id.
  std::vector<Delivery> subscribers(std::uint32_t channel_id) const;
  bool has_subscribers(std::uint32_t channel_id) const;
  std::size_t client_count() const { return clients_.size(); }
  /// Bumped on every new subscription to the channel: lets the node send the newest sample to a
  /// new subscriber instead of waiting for the next one.
  std::uint64_t subscribe_generation(std::uint32_t channel_id) const;

 private:
  struct Client {
    std::map<std::uint32_t, std::uint32_t> channel_of_subscription;  // subscription id -> channel id
  };
  std::string server_name_;
  std::string session_id_;
  std::vector<Channel> channels_;
  std::vector<bool> advertised_;
  std::vector<std::uint64_t> generation_;
  std::map<ClientId, Client> clients_;
};

}  // namespace mav::viewer::foxglove
