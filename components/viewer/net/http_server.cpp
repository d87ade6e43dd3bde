// C++17 translation unit, as websocket_server.cpp (Debian's httplib is built the same way).
#include "mav_viewer_net/http_server.hpp"

#include <httplib.h>

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace mav::viewer::net {

struct HttpServer::Impl {
  std::function<HttpResponse(const std::string&, const HttpServer::Query&)> handler;
  int threads = 2;
  httplib::Server server;
  std::thread thread;
  std::mutex lifecycle_mutex;
  bool running = false;
};

HttpServer::HttpServer(std::function<HttpResponse(const std::string& path, const Query& query)> handler, int threads)
    : impl_(std::make_unique<Impl>()) {
  impl_->handler = std::move(handler);
  impl_->threads = std::clamp(threads, 1, 16);
}

HttpServer::~HttpServer() { stop(); }

std::uint16_t HttpServer::start(const std::string& address, std::uint16_t port) {
  std::lock_guard<std::mutex> lock(impl_->lifecycle_mutex);
  Impl& d = *impl_;
  if (d.running) throw std::logic_error("http server already started");
  const int threads = d.threads;
  d.server.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  // A pool thread serves one keep-alive connection until it idles out: a short idle timeout
  // frees threads held by a browser's spare connections (it opens up to 6 per host).
  d.server.set_keep_alive_timeout(1);
  // httplib's default also sets SO_REUSEPORT, which lets a second server bind the same port and
  // take half the connections; SO_REUSEADDR alone makes a port in use an error, as it should be.
  d.server.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, reinterpret_cast<const void*>(&yes), sizeof yes);
  });
  d.server.Get(R"(/.*)", [&d](const httplib::Request& req, httplib::Response& res) {
    HttpResponse r;
    try {
      HttpServer::Query query;
      for (const auto& [k, v] : req.params) query[k] = v;
      r = d.handler(req.path, query);
    } catch (const std::exception& e) {
      r = {500, "text/plain", std::string("viewer: ") + e.what() + "\n"};
    }
    res.status = r.status;
    res.set_header("Cache-Control", "no-store");
    res.set_content(std::move(r.body), r.content_type.c_str());
  });
  int bound = port;
  if (port == 0) {
    bound = d.server.bind_to_any_port(address.c_str());
    if (bound < 0) throw std::runtime_error("http: cannot listen on " + address + ":0");
  } else if (!d.server.bind_to_port(address.c_str(), port)) {
    throw std::runtime_error("http: cannot listen on " + address + ":" + std::to_string(port) +
                             " (in use, or not an address of this machine)");
  }
  d.thread = std::thread([&d] { d.server.listen_after_bind(); });
  d.running = true;
  return static_cast<std::uint16_t>(bound);
}

void HttpServer::stop() {
  std::lock_guard<std::mutex> lock(impl_->lifecycle_mutex);
  Impl& d = *impl_;
  if (!d.running) return;
  d.running = false;
  d.server.stop();
  if (d.thread.joinable()) d.thread.join();
}

}  // namespace mav::viewer::net
