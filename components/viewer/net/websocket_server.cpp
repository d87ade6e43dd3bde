// C++17 translation unit: websocketpp 0.8's headers are not valid C++20. Built with
// ASIO_STANDALONE (CMake): websocketpp on Debian's standalone Asio, no Boost.
#include "mav_viewer_net/websocket_server.hpp"

#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

namespace mav::viewer::net {

namespace {
using Server = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
}  // namespace

struct WebSocketServer::Impl {
  std::string subprotocol;
  Handlers handlers;
  Server server;
  std::thread io_thread;
  std::atomic<bool> running{false};
  std::atomic<bool> stopping{false};  // pending accepts and handshakes fail on purpose then
  std::mutex lifecycle_mutex;
  // Touched on the I/O thread only.
  std::map<ConnectionId, Handle> by_id;
  std::map<Handle, ConnectionId, std::owner_less<Handle>> by_handle;
  ConnectionId next_id = 1;
  std::atomic<std::size_t> open_count{0};
  std::atomic<std::uint64_t> dropped{0};

  void error(const std::string& what) {
    if (handlers.on_error) handlers.on_error(what);
  }

  bool validate(Handle h) {
    Server::connection_ptr con = server.get_con_from_hdl(h);
    for (const std::string& offered : con->get_requested_subprotocols()) {
      if (offered == subprotocol) {
        con->select_subprotocol(subprotocol);
        return true;
      }
    }
    con->set_status(websocketpp::http::status_code::bad_request);
    con->set_body("this server speaks the WebSocket subprotocol " + subprotocol + " only\n");
    return false;
  }

  void opened(Handle h) {
    const ConnectionId id = next_id++;
    by_id[id] = h;
    by_handle[h] = id;
    ++open_count;
    if (handlers.on_open) handlers.on_open(id);
  }

  void closed(Handle h) {
    const auto it = by_handle.find(h);
    if (it == by_handle.end()) return;
    const ConnectionId id = it->second;
    by_handle.erase(it);
    by_id.erase(id);
    --open_count;
    if (handlers.on_close) handlers.on_close(id);
  }

  void message(Handle h, Server::message_ptr m) {
    const auto it = by_handle.find(h);
    if (it == by_handle.end() || !handlers.on_message) return;
    handlers.on_message(it->second, m->get_payload(), m->get_opcode() == websocketpp::frame::opcode::binary);
  }

  void write(ConnectionId id, const std::string& payload, bool binary, bool droppable, std::size_t max_buffered) {
    const auto it = by_id.find(id);
    if (it == by_id.end()) {
      if (droppable) ++dropped;
      return;
    }
    websocketpp::lib::error_code ec;
    Server::connection_ptr con = server.get_con_from_hdl(it->second, ec);
    if (ec || !con) {
      if (droppable) ++dropped;
      return;
    }
    if (droppable && con->get_buffered_amount() > max_buffered) {
      ++dropped;
      return;
    }
    ec = con->send(payload, binary ? websocketpp::frame::opcode::binary : websocketpp::frame::opcode::text);
    if (ec) {
      if (droppable) ++dropped;
      error("websocket: send to connection " + std::to_string(id) + " failed: " + ec.message());
    }
  }
};

WebSocketServer::WebSocketServer(std::string subprotocol, Handlers handlers) : impl_(std::make_unique<Impl>()) {
  impl_->subprotocol = std::move(subprotocol);
  impl_->handlers = std::move(handlers);
}

WebSocketServer::~WebSocketServer() { stop(); }

std::uint16_t WebSocketServer::start(const std::string& address, std::uint16_t port) {
  std::lock_guard<std::mutex> lock(impl_->lifecycle_mutex);
  if (impl_->running) throw std::logic_error("websocket server already started");
  Impl& d = *impl_;
  const std::string where = address + ":" + std::to_string(port);
  d.server.clear_access_channels(websocketpp::log::alevel::all);
  d.server.clear_error_channels(websocketpp::log::elevel::all);
  websocketpp::lib::error_code ec;
  d.server.init_asio(ec);
  if (ec) throw std::runtime_error("websocket: cannot start on " + where + ": " + ec.message());
  d.server.set_reuse_addr(true);
  // Clients send small JSON requests only; anything large is not this protocol.
  d.server.set_max_message_size(1 << 20);
  d.server.set_socket_init_handler([](Handle, asio::ip::tcp::socket& s) {
    asio::error_code ignored;
    s.set_option(asio::ip::tcp::no_delay(true), ignored);  // frames go out as they are sent
  });
  d.server.set_validate_handler([&d](Handle h) { return d.validate(h); });
  d.server.set_open_handler([&d](Handle h) { d.opened(h); });
  d.server.set_close_handler([&d](Handle h) { d.closed(h); });
  d.server.set_fail_handler([&d](Handle h) {
    websocketpp::lib::error_code e;
    Server::connection_ptr con = d.server.get_con_from_hdl(h, e);
    if (con && !d.stopping) d.error("websocket: connection failed: " + con->get_ec().message());
  });
  d.server.set_message_handler([&d](Handle h, Server::message_ptr m) { d.message(h, m); });

  asio::error_code aec;
  const asio::ip::address ip = asio::ip::make_address(address, aec);
  if (aec) throw std::runtime_error("websocket: cannot listen on " + where + ": bad address: " + aec.message());
  d.server.listen(asio::ip::tcp::endpoint(ip, port), ec);
  if (ec) throw std::runtime_error("websocket: cannot listen on " + where + ": " + ec.message());
  d.server.start_accept(ec);
  if (ec) throw std::runtime_error("websocket: cannot accept on " + where + ": " + ec.message());
  const std::uint16_t bound = d.server.get_local_endpoint(aec).port();
  d.io_thread = std::thread([&d] {
    try {
      d.server.run();
    } catch (const std::exception& e) {
      d.error(std::string("websocket: I/O thread stopped: ") + e.what());
    }
  });
  d.running = true;
  return bound;
}

void WebSocketServer::stop() {
  std::lock_guard<std::mutex> lock(impl_->lifecycle_mutex);
  Impl& d = *impl_;
  if (!d.running) return;
  d.running = false;
  d.stopping = true;
  asio::post(d.server.get_io_service(), [&d] {
    websocketpp::lib::error_code ec;
    d.server.stop_listening(ec);
    for (const auto& [id, h] : d.by_id) d.server.close(h, websocketpp::close::status::going_away, "viewer stopping", ec);
    // A moment for the close handshakes; then the loop ends whatever is left.
    d.server.set_timer(200, [&d](const websocketpp::lib::error_code&) { d.server.stop(); });
  });
  if (d.io_thread.joinable()) d.io_thread.join();
  // Connections whose close handshake did not finish in time are closed now.
  for (const auto& [id, h] : d.by_id) {
    --d.open_count;
    if (d.handlers.on_close) d.handlers.on_close(id);
  }
  d.by_id.clear();
  d.by_handle.clear();
}

bool WebSocketServer::send(ConnectionId connection, std::string payload, bool binary, bool droppable,
                           std::size_t max_buffered_bytes) {
  Impl& d = *impl_;
  if (!d.running) return false;
  // Everything that touches connections runs on the I/O thread.
  asio::post(d.server.get_io_service(), [&d, connection, payload = std::move(payload), binary, droppable,
                                         max_buffered_bytes] {
    d.write(connection, payload, binary, droppable, max_buffered_bytes);
  });
  return true;
}

std::size_t WebSocketServer::connections() const { return impl_->open_count.load(); }
std::uint64_t WebSocketServer::dropped() const { return impl_->dropped.load(); }

}  // namespace mav::viewer::net
