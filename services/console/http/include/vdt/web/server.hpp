// A small HTTP/1.1 + WebSocket + MJPEG server on Boost.Beast, shared by the console and the renderer. One I/O
// thread owns every connection; other threads hand it work (broadcasts) through post, so no session state is
// ever touched by two threads. Every client of a stream has a latest-item slot: a slow client gets the newest
// frame when it is ready for one and never holds the producer or the other clients back.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

namespace vdt::web {

struct Request {
  std::string method;
  std::string target;  // as sent: path and query
  std::string path;
  std::string query;
  std::string host;
  std::string origin;
  std::string body;
  std::string remote;
};

struct Response {
  unsigned status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  static Response text(unsigned status, std::string body);
  static Response json(std::string body);
};

// The value of key in a query string ("a=1&b=2"), or empty.
std::string query_value(const std::string& query, const std::string& key);

class WebSocketSession {
 public:
  virtual ~WebSocketSession() = default;
  // Both may be called from any thread.
  virtual void send_text(std::string text) = 0;                          // queued; too many unsent closes it
  virtual void send_latest(std::shared_ptr<const std::string> binary) = 0;  // replaces an unsent one
  virtual void close(const std::string& reason) = 0;
  virtual std::uint64_t id() const = 0;
  virtual const std::string& remote() const = 0;
  virtual std::uint64_t frames_sent() const = 0;
  virtual std::uint64_t frames_dropped() const = 0;
};
using SessionPtr = std::shared_ptr<WebSocketSession>;

struct WebSocketHandlers {
  std::function<void(const SessionPtr&, const Request&)> on_open = [](const SessionPtr&, const Request&) {};
  std::function<void(const SessionPtr&, std::string&& message, bool binary)> on_message =
      [](const SessionPtr&, std::string&&, bool) {};
  std::function<void(const SessionPtr&)> on_close = [](const SessionPtr&) {};
  std::size_t max_message_bytes = 64 * 1024;  // larger: the connection is closed with 1009 (message too big)
  std::size_t max_queued_texts = 256;
};

struct ServerStats {
  std::uint64_t http_requests = 0, refused_origin = 0, websocket_sessions = 0, mjpeg_clients = 0;
};

// Which pages may open a WebSocket: the same host:port the page came from (the console, whose socket flies the
// vehicle), or any page served from a loopback address (the renderer's view-only stream, which the console's
// page on another port shows).
enum class OriginPolicy { same_host, loopback };

class Server {
 public:
  // Binds at once (port 0: the kernel chooses); throws std::runtime_error naming the address on failure.
  Server(const std::string& address, std::uint16_t port);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Routes are set before start().
  void handle(const std::string& path, std::function<Response(const Request&)> handler);
  void fallback(std::function<Response(const Request&)> handler);
  void websocket(const std::string& path, WebSocketHandlers handlers);
  void mjpeg(const std::string& path);
  void origin_policy(OriginPolicy policy);
  void start();
  void stop();

  std::uint16_t port() const;
  const std::string& address() const;

  // From any thread: every WebSocket client of path / every MJPEG client.
  void broadcast_text(const std::string& path, std::string text);
  void broadcast_latest(const std::string& path, std::shared_ptr<const std::string> binary);
  // A JPEG for the MJPEG clients; headers (X-Timestamp ...) go into the part's header.
  void publish_mjpeg(const std::string& jpeg, const std::vector<std::pair<std::string, std::string>>& headers);
  std::size_t websocket_clients(const std::string& path) const;
  std::size_t mjpeg_clients() const;
  ServerStats stats() const;

  struct Impl;

 private:
  std::shared_ptr<Impl> impl_;
};

}  // namespace vdt::web
