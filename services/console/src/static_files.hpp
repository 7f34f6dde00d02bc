// The page's files from the web root: only regular files under it, with a known type; nothing else.
#pragma once

#include <filesystem>

#include "vdt/web/server.hpp"

namespace vdt::console {

web::Response serve_static(const std::filesystem::path& root, const web::Request& request);

}  // namespace vdt::console
