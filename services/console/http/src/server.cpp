#include "vdt/web/server.hpp"

#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <array>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>

namespace vdt::web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace ws = beast::websocket;
using tcp = asio::ip::tcp;

Response Response::text(unsigned status, std::string body) {
  Response r;
  r.status = status;
  r.body = std::move(body);
  return r;
}

Response Response::json(std::string body) {
  Response r;
  r.content_type = "application/json";
  r.body = std::move(body);
  return r;
}

std::string query_value(const std::string& query, const std::string& key) {
  std::size_t pos = 0;
  while (pos <= query.size()) {
    const auto amp = query.find('&', pos);
    const std::string part = query.substr(pos, amp == std::string::npos ? std::string::npos : amp - pos);
    const auto eq = part.find('=');
    if (part.substr(0, eq) == key) return eq == std::string::npos ? std::string() : part.substr(eq + 1);
    if (amp == std::string::npos) break;
    pos = amp + 1;
  }
  return {};
}

namespace {

// Origin "http://host:port" must name the Host the page was served from: another web site open in the
// operator's browser must not reach the console's WebSocket (cross-site WebSocket hijacking).
bool origin_allowed(const std::string& origin, const std::string& host, OriginPolicy policy) {
  if (origin.empty()) return true;  // not a browser (tests, tools)
  const auto scheme = origin.find("://");
  if (scheme == std::string::npos) return false;
  const std::string authority = origin.substr(scheme + 3);
  if (authority == host) return true;
  if (policy != OriginPolicy::loopback) return false;
  const std::string name = authority.substr(0, authority.rfind(':'));
  return name == "localhost" || name.rfind("127.", 0) == 0 || name == "[::1]";
}

}  // namespace

struct MjpegPart {
  std::string bytes;  // boundary, part headers, JPEG, CRLF
};

class WsSessionImpl;
class MjpegSession;

struct Server::Impl : std::enable_shared_from_this<Server::Impl> {
  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  std::string address;
  std::uint16_t port = 0;
  std::map<std::string, std::function<Response(const Request&)>> routes;
  std::function<Response(const Request&)> fallback = [](const Request&) { return Response::text(404, "not found\n"); };
  std::map<std::string, WebSocketHandlers> ws_routes;
  std::string mjpeg_path;
  OriginPolicy policy = OriginPolicy::same_host;
  std::thread thread;
  std::atomic<bool> running{false};
  // Touched only on the I/O thread.
  std::map<std::string, std::vector<std::weak_ptr<WsSessionImpl>>> ws_sessions;
  std::vector<std::shared_ptr<MjpegSession>> mjpeg_sessions;  // strong: an idle stream has no pending write
  std::atomic<std::size_t> mjpeg_count{0};
  mutable std::mutex counts_mutex;
  std::map<std::string, std::size_t> ws_counts;
  std::atomic<std::uint64_t> next_id{1};
  std::atomic<std::uint64_t> http_requests{0}, refused_origin{0}, ws_total{0}, mjpeg_total{0};

  void accept();
  void count_ws(const std::string& path, int delta) {
    std::lock_guard lock(counts_mutex);
    ws_counts[path] = static_cast<std::size_t>(static_cast<long>(ws_counts[path]) + delta);
  }
};

class WsSessionImpl final : public WebSocketSession, public std::enable_shared_from_this<WsSessionImpl> {
 public:
  WsSessionImpl(tcp::socket socket, std::shared_ptr<Server::Impl> server, const WebSocketHandlers& handlers,
                std::string path, std::string remote)
      : ws_(std::move(socket)), server_(std::move(server)), handlers_(handlers), path_(std::move(path)),
        remote_(std::move(remote)), id_(server_->next_id++) {}

  void start(http::request<http::string_body> req, Request request) {
    ws_.set_option(ws::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(handlers_.max_message_bytes);
    ws_.async_accept(req, [self = shared_from_this(), request = std::move(request)](beast::error_code ec) {
      if (ec) return;
      self->open_ = true;
      self->server_->ws_sessions[self->path_].push_back(self);
      self->server_->count_ws(self->path_, +1);
      self->server_->ws_total++;
      self->handlers_.on_open(self, request);
      self->read();
    });
  }

  void send_text(std::string text) override {
    asio::post(server_->io, [self = shared_from_this(), t = std::make_shared<const std::string>(std::move(text))] {
      if (!self->open_) return;
      if (self->texts_.size() >= self->handlers_.max_queued_texts) {
        self->close("client too slow: " + std::to_string(self->texts_.size()) + " messages unsent");
        return;
      }
      self->texts_.push_back(t);
      self->write_next();
    });
  }

  void send_latest(std::shared_ptr<const std::string> binary) override {
    asio::post(server_->io, [self = shared_from_this(), b = std::move(binary)]() mutable { self->offer(std::move(b)); });
  }

  // On the I/O thread.
  void offer(std::shared_ptr<const std::string> b) {
    if (!open_) return;
    if (latest_) ++dropped_;
    latest_ = std::move(b);
    write_next();
  }

  void close(const std::string& reason) override {
    asio::post(server_->io, [self = shared_from_this(), reason] {
      if (!self->open_ || self->closing_) return;
      self->closing_ = true;
      ws::close_reason cr(ws::close_code::policy_error, reason.substr(0, 120));
      self->ws_.async_close(cr, [self](beast::error_code) { self->finish(); });
    });
  }

  std::uint64_t id() const override { return id_; }
  const std::string& remote() const override { return remote_; }
  std::uint64_t frames_sent() const override { return sent_.load(); }
  std::uint64_t frames_dropped() const override { return dropped_.load(); }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->finish();
        return;
      }
      std::string m = beast::buffers_to_string(self->buffer_.data());
      self->buffer_.consume(self->buffer_.size());
      const bool binary = !self->ws_.got_text();
      self->handlers_.on_message(self, std::move(m), binary);
      self->read();
    });
  }

  void write_next() {
    if (writing_ || closing_ || !open_) return;
    std::shared_ptr<const std::string> msg;
    bool binary = false;
    if (!texts_.empty()) {
      msg = texts_.front();
      texts_.pop_front();
    } else if (latest_) {
      msg = std::move(latest_);
      binary = true;
    } else {
      return;
    }
    writing_ = true;
    ws_.binary(binary);
    ws_.async_write(asio::buffer(*msg), [self = shared_from_this(), msg, binary](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (ec) {
        self->finish();
        return;
      }
      if (binary) ++self->sent_;
      self->write_next();
    });
  }

  void finish() {
    if (!open_) return;
    open_ = false;
    server_->count_ws(path_, -1);
    handlers_.on_close(shared_from_this());
  }

  ws::stream<beast::tcp_stream> ws_;
  std::shared_ptr<Server::Impl> server_;
  const WebSocketHandlers& handlers_;
  std::string path_, remote_;
  std::uint64_t id_;
  beast::flat_buffer buffer_;
  std::deque<std::shared_ptr<const std::string>> texts_;
  std::shared_ptr<const std::string> latest_;
  bool open_ = false, writing_ = false, closing_ = false;
  std::atomic<std::uint64_t> sent_{0}, dropped_{0};
};

class MjpegSession : public std::enable_shared_from_this<MjpegSession> {
 public:
  MjpegSession(beast::tcp_stream stream, std::shared_ptr<Server::Impl> server)
      : stream_(std::move(stream)), server_(std::move(server)) {}

  void start() {
    header_ = std::make_shared<const std::string>(
        "HTTP/1.1 200 OK\r\nContent-Type: multipart/x-mixed-replace; boundary=vdtframe\r\n"
        "Cache-Control: no-cache, no-store\r\nPragma: no-cache\r\nConnection: close\r\n\r\n");
    writing_ = true;
    stream_.expires_after(std::chrono::seconds(10));
    asio::async_write(stream_, asio::buffer(*header_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (ec) return self->finish();
      self->open_ = true;
      self->server_->mjpeg_sessions.push_back(self);
      self->server_->mjpeg_count++;
      self->server_->mjpeg_total++;
      self->watch_for_close();
      self->write_next();
    });
  }

  bool closed() const { return !open_; }

  void offer(std::shared_ptr<const MjpegPart> p) {
    latest_ = std::move(p);
    write_next();
  }

 private:
  void write_next() {
    if (writing_ || !open_ || !latest_) return;
    auto part = std::move(latest_);
    writing_ = true;
    stream_.expires_after(std::chrono::seconds(10));  // a client that reads nothing for 10 s is dropped
    asio::async_write(stream_, asio::buffer(part->bytes), [self = shared_from_this(), part](beast::error_code ec, std::size_t) {
      self->writing_ = false;
      if (ec) return self->finish();
      self->write_next();
    });
  }

  // The client sends nothing after its request; a read that ends means it went away.
  void watch_for_close() {
    stream_.socket().async_read_some(asio::buffer(sink_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->finish();
      self->watch_for_close();
    });
  }

  void finish() {
    if (!open_) return;
    open_ = false;
    server_->mjpeg_count--;
    std::erase_if(server_->mjpeg_sessions, [](const auto& s) { return s->closed(); });
    beast::error_code ignored;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ignored);
  }

  beast::tcp_stream stream_;
  std::shared_ptr<Server::Impl> server_;
  std::shared_ptr<const std::string> header_;
  std::shared_ptr<const MjpegPart> latest_;
  std::array<char, 512> sink_{};
  bool writing_ = false, open_ = false;
};

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(tcp::socket socket, std::shared_ptr<Server::Impl> server)
      : stream_(std::move(socket)), server_(std::move(server)) {
    beast::error_code ec;
    const auto ep = stream_.socket().remote_endpoint(ec);
    if (!ec) remote_ = ep.address().to_string() + ":" + std::to_string(ep.port());
  }

  void read() {
    parser_.emplace();
    parser_->header_limit(16 * 1024);
    parser_->body_limit(64 * 1024);
    stream_.expires_after(std::chrono::seconds(30));
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec == http::error::end_of_stream) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
        return;
      }
      if (ec == http::error::body_limit || ec == http::error::header_limit) {
        self->reply(http::request<http::string_body>{}, Response::text(413, "request too large\n"), false);
        return;
      }
      if (ec) return;
      self->dispatch(self->parser_->release());
    });
  }

 private:
  void dispatch(http::request<http::string_body> req) {
    server_->http_requests++;
    Request r;
    r.method = std::string(req.method_string());
    r.target = std::string(req.target());
    const auto q = r.target.find('?');
    r.path = r.target.substr(0, q);
    r.query = q == std::string::npos ? std::string() : r.target.substr(q + 1);
    r.host = std::string(req[http::field::host]);
    r.origin = std::string(req[http::field::origin]);
    r.body = req.body();
    r.remote = remote_;

    if (ws::is_upgrade(req)) {
      const auto it = server_->ws_routes.find(r.path);
      if (it == server_->ws_routes.end()) return reply(req, Response::text(404, "no WebSocket at " + r.path + "\n"), false);
      if (!origin_allowed(r.origin, r.host, server_->policy)) {
        server_->refused_origin++;
        return reply(req, Response::text(403, "origin " + r.origin + " may not open this WebSocket\n"), false);
      }
      stream_.expires_never();
      auto s = std::make_shared<WsSessionImpl>(stream_.release_socket(), server_, it->second, r.path, remote_);
      s->start(std::move(req), std::move(r));
      return;
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head && req.method() != http::verb::post)
      return reply(req, Response::text(405, "method not allowed\n"), false);
    if (!server_->mjpeg_path.empty() && r.path == server_->mjpeg_path) {
      auto s = std::make_shared<MjpegSession>(std::move(stream_), server_);
      s->start();
      return;
    }
    Response resp;
    try {
      const auto it = server_->routes.find(r.path);
      resp = it != server_->routes.end() ? it->second(r) : server_->fallback(r);
    } catch (const std::exception& e) {
      resp = Response::text(500, std::string("internal error: ") + e.what() + "\n");
    }
    reply(req, resp, req.keep_alive());
  }

  void reply(const http::request<http::string_body>& req, const Response& r, bool keep_alive) {
    auto res = std::make_shared<http::response<http::string_body>>(static_cast<http::status>(r.status), req.version() ? req.version() : 11);
    res->set(http::field::server, "aam-vdt");
    res->set(http::field::content_type, r.content_type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    for (const auto& [k, v] : r.headers) res->set(k, v);
    res->keep_alive(keep_alive);
    res->body() = req.method() == http::verb::head ? std::string() : r.body;
    res->prepare_payload();
    if (req.method() == http::verb::head) res->content_length(r.body.size());
    http::async_write(stream_, *res, [self = shared_from_this(), res, keep_alive](beast::error_code ec, std::size_t) {
      if (ec) return;
      if (keep_alive) return self->read();
      beast::error_code ignored;
      self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
    });
  }

  beast::tcp_stream stream_;
  std::shared_ptr<Server::Impl> server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::string remote_;
};

void Server::Impl::accept() {
  acceptor.async_accept([self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (!self->acceptor.is_open()) return;
    if (!ec) {
      socket.set_option(tcp::no_delay(true), ec);
      std::make_shared<HttpSession>(std::move(socket), self)->read();
    }
    self->accept();
  });
}

Server::Server(const std::string& address, std::uint16_t port) : impl_(std::make_shared<Impl>()) {
  boost::system::error_code ec;
  const auto ip = asio::ip::make_address(address, ec);
  if (ec) throw std::runtime_error("not an IP address: '" + address + "'");
  const tcp::endpoint ep(ip, port);
  impl_->acceptor.open(ep.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(ep, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw std::runtime_error("cannot listen on " + address + ":" + std::to_string(port) + ": " + ec.message());
  impl_->address = address;
  impl_->port = impl_->acceptor.local_endpoint().port();
}

Server::~Server() { stop(); }

void Server::handle(const std::string& path, std::function<Response(const Request&)> handler) {
  impl_->routes[path] = std::move(handler);
}
void Server::fallback(std::function<Response(const Request&)> handler) { impl_->fallback = std::move(handler); }
void Server::websocket(const std::string& path, WebSocketHandlers handlers) { impl_->ws_routes[path] = std::move(handlers); }
void Server::mjpeg(const std::string& path) { impl_->mjpeg_path = path; }
void Server::origin_policy(OriginPolicy policy) { impl_->policy = policy; }

void Server::start() {
  if (impl_->running.exchange(true)) return;
  impl_->accept();
  impl_->thread = std::thread([impl = impl_] { impl->io.run(); });
}

void Server::stop() {
  if (!impl_->running.exchange(false)) return;
  asio::post(impl_->io, [impl = impl_] {
    beast::error_code ec;
    impl->acceptor.close(ec);
    impl->mjpeg_sessions.clear();
    impl->io.stop();
  });
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::uint16_t Server::port() const { return impl_->port; }
const std::string& Server::address() const { return impl_->address; }

void Server::broadcast_text(const std::string& path, std::string text) {
  asio::post(impl_->io, [impl = impl_, path, t = std::move(text)] {
    auto& v = impl->ws_sessions[path];
    std::erase_if(v, [](const auto& w) { return w.expired(); });
    for (auto& w : v)
      if (auto s = w.lock()) s->send_text(t);
  });
}

void Server::broadcast_latest(const std::string& path, std::shared_ptr<const std::string> binary) {
  asio::post(impl_->io, [impl = impl_, path, b = std::move(binary)] {
    auto& v = impl->ws_sessions[path];
    std::erase_if(v, [](const auto& w) { return w.expired(); });
    for (auto& w : v)
      if (auto s = w.lock()) s->offer(b);
  });
}

void Server::publish_mjpeg(const std::string& jpeg, const std::vector<std::pair<std::string, std::string>>& headers) {
  if (impl_->mjpeg_count.load() == 0) return;
  auto part = std::make_shared<MjpegPart>();
  part->bytes = "--vdtframe\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(jpeg.size()) + "\r\n";
  for (const auto& [k, v] : headers) part->bytes += k + ": " + v + "\r\n";
  part->bytes += "\r\n";
  part->bytes += jpeg;
  part->bytes += "\r\n";
  asio::post(impl_->io, [impl = impl_, p = std::shared_ptr<const MjpegPart>(std::move(part))] {
    for (auto& s : impl->mjpeg_sessions) s->offer(p);
  });
}

std::size_t Server::websocket_clients(const std::string& path) const {
  std::lock_guard lock(impl_->counts_mutex);
  const auto it = impl_->ws_counts.find(path);
  return it == impl_->ws_counts.end() ? 0 : it->second;
}

std::size_t Server::mjpeg_clients() const { return impl_->mjpeg_count.load(); }

ServerStats Server::stats() const {
  return {impl_->http_requests.load(), impl_->refused_origin.load(), impl_->ws_total.load(), impl_->mjpeg_total.load()};
}

}  // namespace vdt::web
