#pragma once
// The server side of the Foxglove WebSocket protocol, subprotocol `foxglove.websocket.v1`
// (ws-protocol docs/spec.md): the JSON text messages a server sends (serverInfo, advertise,
// unadvertise, status), the binary messageData frame, and the client's subscribe/unsubscribe
// requests parsed. Framing only: which client sees what is FoxgloveSession's business.
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace mav::viewer::foxglove {

/// The WebSocket subprotocol the server selects in the handshake (the client offers it).
inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
/// First byte of a server-to-client binary message carrying a message payload.
inline constexpr std::uint8_t kOpMessageData = 0x01;
/// Bytes before the payload in a messageData frame: opcode, uint32 subscription id, uint64 time.
inline constexpr std::size_t kMessageDataHeaderBytes = 1 + 4 + 8;

/// One channel as advertised: `schema` is text in `schema_encoding` (for `json` channels a JSON
/// Schema, and schema_encoding may stay empty: it is then the message encoding).
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;     ///< "json", "cdr", "protobuf", ...
  std::string schema_name;  ///< "foxglove.CompressedImage"
  std::string schema;
  std::string schema_encoding;
};

enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };

/// {"op":"serverInfo","name":...,"capabilities":[...],"sessionId":...}: the first message a
/// client gets. The viewer declares no optional capability (no client publishing, no time).
std::string server_info_json(std::string_view name, const std::vector<std::string>& capabilities,
                             std::string_view session_id);
/// {"op":"advertise","channels":[{"id","topic","encoding","schemaName","schema"[,"schemaEncoding"]}]}
std::string advertise_json(std::span<const Channel> channels);
/// {"op":"unadvertise","channelIds":[...]}
std::string unadvertise_json(std::span<const std::uint32_t> channel_ids);
/// {"op":"status","level":0|1|2,"message":...}
std::string status_json(StatusLevel level, std::string_view message);

/// The binary messageData frame: 0x01, subscription id (uint32 LE), receive time in ns (uint64
/// LE), then the payload bytes as the channel's encoding has them.
std::vector<std::uint8_t> message_data_frame(std::uint32_t subscription_id, std::uint64_t receive_t_ns,
                                             std::span<const std::uint8_t> payload);
std::vector<std::uint8_t> message_data_frame(std::uint32_t subscription_id, std::uint64_t receive_t_ns,
                                             std::string_view payload);
/// The same frame as a byte string (what a WebSocket library sends).
std::string message_data_frame_string(std::uint32_t subscription_id, std::uint64_t receive_t_ns,
                                      std::string_view payload);

/// A client text message that is not valid for this server: what() says what and where.
class ProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct SubscriptionRequest {
  std::uint32_t id = 0;          ///< chosen by the client
  std::uint32_t channel_id = 0;  ///< from an advertise
};

/// What a client asked for in one text message.
struct ClientRequest {
  enum class Kind { kSubscribe, kUnsubscribe, kUnsupported };
  Kind kind = Kind::kUnsupported;
  std::string op;                                  ///< the message's "op"
  std::vector<SubscriptionRequest> subscriptions;  ///< kSubscribe
  std::vector<std::uint32_t> unsubscribe_ids;      ///< kUnsubscribe
};

/// Parses a client's JSON text message. An op this server does not implement (advertise,
/// getParameters, ...) comes back as kUnsupported with its name; malformed JSON, a missing
/// "op", or a subscribe/unsubscribe whose ids are not uint32 numbers throws ProtocolError.
ClientRequest parse_client_text(std::string_view text);

}  // namespace mav::viewer::foxglove
