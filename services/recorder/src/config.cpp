#include "vdt/recorder/config.hpp"

#include <algorithm>
#include <ctime>

namespace vdt::recorder {
namespace {

std::vector<std::string> read_patterns(const config::Node& section, std::string_view key,
                                       const std::vector<std::string>& catalog_topics) {
  auto node = section.find(key);
  if (!node) return {};
  if (!node->is_sequence()) node->fail("expected a list of topic patterns, e.g. [\"vdt/*/vehicle_state\"]");
  std::vector<std::string> out;
  for (const auto& element : node->elements()) {
    const auto pattern = element.as<std::string>();
    try {
      check_pattern(pattern);
    } catch (const PatternError& e) {
      element.fail(e.what());
    }
    const bool any = std::any_of(catalog_topics.begin(), catalog_topics.end(),
                                 [&](const std::string& t) { return glob_match(pattern, t); });
    if (!any) element.fail("pattern '" + pattern + "' selects no topic of the catalog");
    out.push_back(pattern);
  }
  return out;
}

}  // namespace

mcap::Compression parse_compression(const std::string& word) {
  if (word == "zstd") return mcap::Compression::kZstd;
  if (word == "lz4") return mcap::Compression::kLz4;
  if (word == "none") return mcap::Compression::kNone;
  throw std::invalid_argument("compression '" + word + "': expected zstd, lz4 or none");
}

RecorderConfig read_config(const config::Node& root, const std::vector<std::string>& catalog_topics) {
  RecorderConfig c;
  auto section = root.find("recorder");
  if (!section) return c;
  if (!section->is_map()) section->fail("expected a mapping of recorder settings");
  const auto& s = *section;
  c.output_dir = s.get<std::string>("output_dir", c.output_dir.string());
  if (c.output_dir.empty()) s.child("output_dir").fail("empty output directory");
  c.file_name = s.get<std::string>("file_name", c.file_name);
  try {
    expand_file_name(c.file_name, std::chrono::system_clock::now(), "host", 0, 1);
  } catch (const std::invalid_argument& e) {
    s.child("file_name").fail(e.what());
  }
  if (s.has("include")) c.topics.include = read_patterns(s, "include", catalog_topics);
  if (c.topics.include.empty()) s.child("include").fail("empty list: nothing would be recorded");
  c.topics.exclude = read_patterns(s, "exclude", catalog_topics);
  c.compression = parse_compression(s.get_choice("compression", {"zstd", "lz4", "none"}, "zstd"));
  c.compression_level =
      static_cast<int>(s.get_in("compression_level", c.compression == mcap::Compression::kLz4 ? 0 : 1,
                                c.compression == mcap::Compression::kLz4 ? 12 : 19, 1));
  c.chunk_size_bytes =
      static_cast<uint64_t>(s.get_in("chunk_size_bytes", 4096, 256.0 * 1024 * 1024, 1024 * 1024));
  c.chunk_duration = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(s.get_in("chunk_duration_s", 0.01, 10.0, 1.0)));
  if (auto split = s.find("split")) {
    if (!split->is_map()) split->fail("expected a mapping with max_bytes and/or max_duration_s");
    c.split_max_bytes = static_cast<uint64_t>(split->get_in("max_bytes", 0, 1e13, 0));
    if (c.split_max_bytes != 0 && c.split_max_bytes < 64 * 1024)
      split->child("max_bytes").fail("at least 65536 bytes, or 0 for no split by size");
    c.split_max_duration = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(split->get_in("max_duration_s", 0, 7 * 86400.0, 0)));
    if (c.split_max_duration.count() != 0 && c.split_max_duration < std::chrono::seconds(1))
      split->child("max_duration_s").fail("at least 1 s, or 0 for no split by duration");
  }
  c.queue_capacity = static_cast<size_t>(s.get_in("queue_capacity", 16, 1e8, 65536));
  if (s.has("reader_history_depth"))
    s.child("reader_history_depth")
        .fail("replaced by reader_max_samples: the readers keep all samples now, up to that many per vehicle of a topic");
  c.reader_max_samples = static_cast<int32_t>(s.get_in("reader_max_samples", 256, 1e7, c.reader_max_samples));
  c.sync = s.get_choice("sync", {"none", "fdatasync"}, "none") == "fdatasync" ? mcap::SyncPolicy::kFdatasync
                                                                              : mcap::SyncPolicy::kNone;
  return c;
}

std::string expand_file_name(const std::string& pattern, std::chrono::system_clock::time_point when,
                             const std::string& host, int domain, int pid) {
  const std::time_t t = std::chrono::system_clock::to_time_t(when);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char date[16], clock[16];
  std::strftime(date, sizeof date, "%Y%m%d", &utc);
  std::strftime(clock, sizeof clock, "%H%M%S", &utc);
  std::string out;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '{') {
      out += pattern[i];
      continue;
    }
    const size_t end = pattern.find('}', i);
    if (end == std::string::npos)
      throw std::invalid_argument("'{' at position " + std::to_string(i) + " never closed");
    const std::string key = pattern.substr(i + 1, end - i - 1);
    if (key == "date")
      out += date;
    else if (key == "time")
      out += clock;
    else if (key == "host")
      out += host;
    else if (key == "domain")
      out += std::to_string(domain);
    else if (key == "pid")
      out += std::to_string(pid);
    else
      throw std::invalid_argument("unknown placeholder {" + key +
                                  "}; known: {date} {time} {host} {domain} {pid}");
    i = end;
  }
  if (out.empty() || out.find('/') != std::string::npos || out == "." || out == "..")
    throw std::invalid_argument("file name '" + out + "' must be a plain, non-empty file name (no '/')");
  return out;
}

}  // namespace vdt::recorder
