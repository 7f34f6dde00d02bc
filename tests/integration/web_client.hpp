// Test-side HTTP and WebSocket clients (Boost.Beast, synchronous) for the console and the renderer.
#pragma once

#include <utility>  // before Asio: Boost 1.74 uses std::exchange without including it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <chrono>
#include <optional>
#include <regex>
#include <string>

namespace vdt::testing {

namespace web_asio = boost::asio;
namespace web_beast = boost::beast;

struct HttpReply {
  unsigned status = 0;
  std::string content_type;
  std::string body;
};

inline HttpReply http_get(std::uint16_t port, const std::string& target) {
  web_asio::io_context io;
  web_asio::ip::tcp::socket socket(io);
  socket.connect({web_asio::ip::make_address("127.0.0.1"), port});
  namespace http = web_beast::http;
  http::request<http::empty_body> req(http::verb::get, target, 11);
  req.set(http::field::host, "127.0.0.1:" + std::to_string(port));
  http::write(socket, req);
  web_beast::flat_buffer buf;
  http::response_parser<http::string_body> parser;
  parser.body_limit(64 * 1024 * 1024);
  http::read(socket, buf, parser);
  const auto& res = parser.get();
  return {res.result_int(), std::string(res[http::field::content_type]), res.body()};
}

class WsClient {
 public:
  // Connects and opens the WebSocket at path; origin empty: no Origin header (not a browser).
  WsClient(std::uint16_t port, const std::string& path, const std::string& origin = {}, int receive_buffer = 0)
      : ws_(io_) {
    auto& s = web_beast::get_lowest_layer(ws_);
    s.open(web_asio::ip::tcp::v4());
    if (receive_buffer > 0) s.set_option(web_asio::socket_base::receive_buffer_size(receive_buffer));
    s.connect({web_asio::ip::make_address("127.0.0.1"), port});
    if (!origin.empty())
      ws_.set_option(web_beast::websocket::stream_base::decorator(
          [origin](web_beast::websocket::request_type& r) { r.set(web_beast::http::field::origin, origin); }));
    ws_.handshake("127.0.0.1:" + std::to_string(port), path);
  }
  void send(const std::string& text) {
    ws_.text(true);
    ws_.write(web_asio::buffer(text));
  }
  void send_binary(const std::string& data) {
    ws_.binary(true);
    ws_.write(web_asio::buffer(data));
  }
  // The next message, or nullopt after the timeout (the connection is then unusable: make a new one).
  std::optional<std::string> receive(std::chrono::milliseconds timeout, bool* binary = nullptr) {
    web_beast::flat_buffer buf;
    web_beast::error_code result = web_asio::error::would_block;
    ws_.async_read(buf, [&](web_beast::error_code ec, std::size_t) { result = ec; });
    io_.restart();
    io_.run_for(timeout);
    if (result == web_asio::error::would_block) {
      web_beast::get_lowest_layer(ws_).cancel();
      io_.restart();
      io_.run();
      return std::nullopt;
    }
    if (result) return std::nullopt;
    if (binary) *binary = !ws_.got_text();
    return web_beast::buffers_to_string(buf.data());
  }
  // The next text message whose "type" is type, skipping others.
  std::optional<std::string> receive_type(const std::string& type, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    const std::string needle = "\"type\":\"" + type + "\"";
    while (std::chrono::steady_clock::now() < deadline) {
      auto m = receive(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
      if (!m) return std::nullopt;
      if (m->find(needle) != std::string::npos) return m;
    }
    return std::nullopt;
  }
  void close() {
    web_beast::error_code ec;
    ws_.close(web_beast::websocket::close_code::normal, ec);
  }

 private:
  web_asio::io_context io_;
  web_beast::websocket::stream<web_asio::ip::tcp::socket> ws_;
};

// Wall clock in UNIX-epoch nanoseconds, the stamps' clock.
inline std::int64_t wall_clock_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// The port a service printed as "name: http://127.0.0.1:PORT/".
inline std::optional<std::uint16_t> printed_port(const std::string& out, const std::string& name) {
  std::smatch m;
  if (std::regex_search(out, m, std::regex(name + ": http://127\\.0\\.0\\.1:([0-9]+)/")))
    return static_cast<std::uint16_t>(std::stoi(m[1]));
  return std::nullopt;
}

}  // namespace vdt::testing
