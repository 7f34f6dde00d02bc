#include "vdt/testing/files.hpp"

#include <unistd.h>

#include <deque>
#include <fstream>
#include <sstream>

#include "vdt/testing/child_process.hpp"

namespace vdt::testing {
namespace fs = std::filesystem;

fs::path fresh_temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / (name + "-" + std::to_string(::getpid()) + "-" + std::to_string(test_domain_id()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path copy_config(const fs::path& dir, const std::string& name,
                     const std::vector<std::pair<std::string, std::string>>& substitutions) {
  auto text = read_text(fs::path(VDT_SOURCE_DIR) / "config" / name);
  for (const auto& [from, to] : substitutions)
    for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  const auto out = dir / name;
  std::ofstream(out) << text;
  return out;
}

std::string log_tails(const fs::path& dir, std::size_t lines) {
  std::string out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() != ".log") continue;
    std::deque<std::string> tail;
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line);) {
      tail.push_back(line);
      if (tail.size() > lines) tail.pop_front();
    }
    out += "--- " + entry.path().filename().string() + " (last " + std::to_string(tail.size()) + " lines)\n";
    for (const auto& l : tail) out += l + "\n";
  }
  return out;
}

}  // namespace vdt::testing
