#pragma once
// A small HTTP server (Debian's cpp-httplib) for GET requests answered from memory, on a thread
// pool of its own. Plain C++17, no httplib in the header.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>

namespace mav::viewer::net {

struct HttpResponse {
  int status = 200;
  std::string content_type = "text/plain";
  std::string body;
};

class HttpServer {
 public:
  /// Query parameters of a request (?a=1&b=2), the last value of a repeated key.
  using Query = std::map<std::string, std::string>;
  /// `handler` answers GET `path` (without the query string); it runs on the server's threads.
  /// `threads`: size of the pool, [1, 16]; each serves one connection at a time, so it must
  /// exceed the connections one browser opens to a host (6) or requests wait for a free thread.
  HttpServer(std::function<HttpResponse(const std::string& path, const Query& query)> handler, int threads);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  /// Listens on address:port (0: any free port), serves on its own thread; returns the port.
  /// Throws std::runtime_error "http: cannot listen on <addr>:<port>".
  std::uint16_t start(const std::string& address, std::uint16_t port);
  /// Stops serving and joins the threads. Idempotent.
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mav::viewer::net
