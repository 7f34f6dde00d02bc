#include "static_files.hpp"

#include <fstream>
#include <map>
#include <sstream>

namespace vdt::console {

web::Response serve_static(const std::filesystem::path& root, const web::Request& request) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"}, {".css", "text/css; charset=utf-8"},
      {".png", "image/png"}, {".svg", "image/svg+xml"}, {".json", "application/json"}};
  if (request.method != "GET" && request.method != "HEAD") return web::Response::text(405, "method not allowed\n");
  std::string path = request.path == "/" ? "/index.html" : request.path;
  if (path.find("..") != std::string::npos || path.find('\\') != std::string::npos || path.find('\0') != std::string::npos)
    return web::Response::text(400, "bad path\n");
  const std::filesystem::path file = root / path.substr(1);
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(file, ec);
  const auto base = std::filesystem::weakly_canonical(root, ec);
  const auto rel = canonical.lexically_relative(base);
  if (ec || rel.empty() || rel.native().rfind("..", 0) == 0 || !std::filesystem::is_regular_file(canonical))
    return web::Response::text(404, "not found: " + path + "\n");
  const auto type = types.find(canonical.extension().string());
  if (type == types.end()) return web::Response::text(404, "not served: " + path + "\n");
  std::ifstream in(canonical, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  web::Response r;
  r.content_type = type->second;
  r.body = body.str();
  return r;
}

}  // namespace vdt::console
