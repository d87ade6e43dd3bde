// The viewer's servers on loopback, driven by a plain socket client: the WebSocket handshake
// selects the Foxglove subprotocol (and refuses a client that does not offer it), messages go
// both ways, a client that does not read gets droppable messages dropped instead of queued, and
// the HTTP server answers GETs from its handler.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>

#include "mav_viewer/foxglove_protocol.hpp"
#include "mav_viewer_net/http_server.hpp"
#include "mav_viewer_net/websocket_server.hpp"

using namespace mav::viewer;

namespace {

bool wait_until(const std::function<bool()>& p, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!p()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

class Socket {
 public:
  explicit Socket(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    timeval tv{5, 0};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
    connected_ = ::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0;
  }
  ~Socket() { ::close(fd_); }
  bool connected() const { return connected_; }
  void send_all(const std::string& s) {
    for (std::size_t off = 0; off < s.size();) {
      const ssize_t n = ::send(fd_, s.data() + off, s.size() - off, MSG_NOSIGNAL);
      if (n <= 0) return;
      off += static_cast<std::size_t>(n);
    }
  }
  /// Reads until `marker` was seen (or EOF / timeout); returns everything read.
  std::string read_until(const std::string& marker) {
    while (buffer_.find(marker) == std::string::npos) {
      char b[4096];
      const ssize_t n = ::recv(fd_, b, sizeof b, 0);
      if (n <= 0) break;
      buffer_.append(b, static_cast<std::size_t>(n));
    }
    return buffer_;
  }
  std::string read_n(std::size_t n) {
    while (buffer_.size() < n) {
      char b[4096];
      const ssize_t got = ::recv(fd_, b, sizeof b, 0);
      if (got <= 0) break;
      buffer_.append(b, static_cast<std::size_t>(got));
    }
    std::string out = buffer_.substr(0, n);
    buffer_.erase(0, out.size());
    return out;
  }
  void consume(std::size_t n) { buffer_.erase(0, std::min(n, buffer_.size())); }

 private:
  int fd_;
  bool connected_ = false;
  std::string buffer_;
};

std::string handshake(std::uint16_t port, bool offer_foxglove) {
  std::string r = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                  "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                  "Sec-WebSocket-Version: 13\r\n";
  if (offer_foxglove) r += "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n";
  return r + "\r\n";
}

/// A client-to-server text frame (clients must mask: RFC 6455 5.3).
std::string masked_text_frame(const std::string& payload) {
  std::string f;
  f.push_back(static_cast<char>(0x81));
  f.push_back(static_cast<char>(0x80 | payload.size()));  // < 126 bytes
  const unsigned char mask[4] = {0x11, 0x22, 0x33, 0x44};
  for (unsigned char m : mask) f.push_back(static_cast<char>(m));
  for (std::size_t i = 0; i < payload.size(); ++i) f.push_back(static_cast<char>(payload[i] ^ mask[i % 4]));
  return f;
}

struct Events {
  std::mutex mutex;
  std::vector<net::ConnectionId> opened, closed;
  std::vector<std::string> messages;
};

}  // namespace

TEST(WebSocketServer, SelectsTheFoxgloveSubprotocolAndCarriesMessagesBothWays) {
  Events ev;
  net::WebSocketServer* server_ptr = nullptr;
  net::WebSocketServer::Handlers h;
  h.on_open = [&](net::ConnectionId c) {
    std::lock_guard<std::mutex> lock(ev.mutex);
    ev.opened.push_back(c);
    server_ptr->send(c, "hello", false, false, 0);
  };
  h.on_close = [&](net::ConnectionId c) {
    std::lock_guard<std::mutex> lock(ev.mutex);
    ev.closed.push_back(c);
  };
  h.on_message = [&](net::ConnectionId, const std::string& p, bool binary) {
    std::lock_guard<std::mutex> lock(ev.mutex);
    ev.messages.push_back((binary ? "b:" : "t:") + p);
  };
  net::WebSocketServer server(std::string(foxglove::kSubprotocol), h);
  server_ptr = &server;
  const std::uint16_t port = server.start("127.0.0.1", 0);
  ASSERT_GT(port, 0);

  {
    Socket refused(port);
    ASSERT_TRUE(refused.connected());
    refused.send_all(handshake(port, false));
    EXPECT_EQ(refused.read_until("\r\n\r\n").rfind("HTTP/1.1 400", 0), 0u);
  }

  Socket s(port);
  ASSERT_TRUE(s.connected());
  s.send_all(handshake(port, true));
  const std::string reply = s.read_until("\r\n\r\n");
  EXPECT_EQ(reply.rfind("HTTP/1.1 101", 0), 0u) << reply;
  EXPECT_NE(reply.find("Sec-WebSocket-Protocol: foxglove.websocket.v1"), std::string::npos) << reply;
  EXPECT_NE(reply.find("s3pPLMBiTxaQ9kYGzzhZRbK+xOo="), std::string::npos) << reply;  // RFC 6455's example key
  s.consume(reply.find("\r\n\r\n") + 4);
  const std::string frame = s.read_n(7);
  EXPECT_EQ(frame, std::string("\x81\x05hello"));  // unmasked text frame from the server

  s.send_all(masked_text_frame(R"({"op":"subscribe"})"));
  ASSERT_TRUE(wait_until([&] {
    std::lock_guard<std::mutex> lock(ev.mutex);
    return !ev.messages.empty();
  }));
  {
    std::lock_guard<std::mutex> lock(ev.mutex);
    EXPECT_EQ(ev.messages[0], R"(t:{"op":"subscribe"})");
    ASSERT_EQ(ev.opened.size(), 1u);
  }
  EXPECT_EQ(server.connections(), 1u);
  server.stop();
  EXPECT_EQ(server.connections(), 0u);
  std::lock_guard<std::mutex> lock(ev.mutex);
  EXPECT_EQ(ev.closed.size(), 1u);
}

TEST(WebSocketServer, AClientThatDoesNotReadGetsDroppableMessagesDropped) {
  std::atomic<net::ConnectionId> id{0};
  net::WebSocketServer::Handlers h;
  h.on_open = [&](net::ConnectionId c) { id = c; };
  net::WebSocketServer server(std::string(foxglove::kSubprotocol), h);
  const std::uint16_t port = server.start("127.0.0.1", 0);
  Socket s(port);
  s.send_all(handshake(port, true));
  s.read_until("\r\n\r\n");
  ASSERT_TRUE(wait_until([&] { return id.load() != 0; }));
  const std::string big(1 << 20, 'x');
  constexpr int kMessages = 64;  // 64 MiB: far more than the loopback socket buffers hold
  for (int i = 0; i < kMessages; ++i) server.send(id, big, true, true, 64 * 1024);
  ASSERT_TRUE(wait_until([&] { return server.dropped() > 0; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_LT(server.dropped(), static_cast<std::uint64_t>(kMessages));  // the first one always goes
  server.stop();
}

TEST(HttpServer, AnswersGetsFromTheHandler) {
  net::HttpServer server(
      [](const std::string& path, const net::HttpServer::Query& query) {
        if (path == "/" && query.count("x") && query.at("x") == "1") return net::HttpResponse{200, "text/html", "<p>hi</p>"};
        return net::HttpResponse{404, "text/plain", "not found: " + path};
      },
      2);
  const std::uint16_t port = server.start("127.0.0.1", 0);
  ASSERT_GT(port, 0);
  {
    Socket s(port);
    s.send_all("GET /?x=1 HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    const std::string r = s.read_until("</p>");
    EXPECT_EQ(r.rfind("HTTP/1.1 200", 0), 0u) << r;
    EXPECT_NE(r.find("Content-Type: text/html"), std::string::npos) << r;
    EXPECT_NE(r.find("Cache-Control: no-store"), std::string::npos) << r;
    EXPECT_NE(r.find("<p>hi</p>"), std::string::npos) << r;
  }
  {
    Socket s(port);
    s.send_all("GET /nope HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
    const std::string r = s.read_until("/nope");
    EXPECT_EQ(r.rfind("HTTP/1.1 404", 0), 0u) << r;
  }
  net::HttpServer second([](const std::string&, const net::HttpServer::Query&) { return net::HttpResponse{}; }, 1);
  EXPECT_THROW(second.start("127.0.0.1", port), std::runtime_error);  // in use
  server.stop();
}
