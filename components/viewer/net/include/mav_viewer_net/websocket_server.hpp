#pragma once
// A WebSocket server (Debian's websocketpp on standalone Asio) that knows nothing of Foxglove:
// connections, one subprotocol that a client must offer, text and binary messages, and sends
// that never queue without bound. Its I/O runs on one thread of its own; every method is
// thread-safe. This header is plain C++17 and includes no websocketpp: websocketpp 0.8 does not
// compile as C++20, so the implementation is built as C++17 behind it.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace mav::viewer::net {

using ConnectionId = std::uint64_t;

class WebSocketServer {
 public:
  struct Handlers {
    std::function<void(ConnectionId)> on_open;
    std::function<void(ConnectionId)> on_close;
    /// A complete message; `binary` false: text (UTF-8).
    std::function<void(ConnectionId, const std::string& payload, bool binary)> on_message;
    /// Something went wrong that is not a client's normal disconnect (for the log).
    std::function<void(const std::string& what)> on_error;
  };

  /// Clients must offer `subprotocol` in the handshake; the server selects it, and refuses a
  /// client that does not offer it (HTTP 400).
  WebSocketServer(std::string subprotocol, Handlers handlers);
  ~WebSocketServer();
  WebSocketServer(const WebSocketServer&) = delete;
  WebSocketServer& operator=(const WebSocketServer&) = delete;

  /// Listens on address:port (port 0: any free one) and starts the I/O thread; returns the
  /// bound port. Throws std::runtime_error "websocket: cannot listen on <addr>:<port>: <why>".
  std::uint16_t start(const std::string& address, std::uint16_t port);
  /// Closes every connection (going away), stops listening and joins the I/O thread. Idempotent.
  void stop();

  /// Queues one message to a connection. It is dropped (false, counted) when the connection is
  /// gone or, for `droppable` messages, when more than `max_buffered_bytes` are still waiting to
  /// be written to its socket: a client on a slow link skips frames instead of falling behind.
  bool send(ConnectionId connection, std::string payload, bool binary, bool droppable, std::size_t max_buffered_bytes);

  std::size_t connections() const;
  /// Droppable messages not sent because a client's socket was full or it was gone.
  std::uint64_t dropped() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::viewer::net
