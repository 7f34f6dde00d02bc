// The recorder's configuration: the `recorder:` section of its YAML file. Every key is checked (range,
// choice, pattern syntax, patterns that select nothing); errors are config::ConfigError naming file, line,
// key, reason.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

#include "vdt/config/config.hpp"
#include "vdt/mcap/writer.hpp"
#include "vdt/recorder/glob.hpp"

namespace vdt::recorder {

struct RecorderConfig {
  std::filesystem::path output_dir = ".";
  // Placeholders: {date} (YYYYMMDD, UTC), {time} (HHMMSS, UTC), {host}, {domain}, {pid}. No extension:
  // ".mcap" is added, or "_0001.mcap", "_0002.mcap", ... when the recording is split.
  std::string file_name = "vdt_{date}_{time}";
  TopicSelection topics;
  mcap::Compression compression = mcap::Compression::kZstd;
  int compression_level = 1;
  uint64_t chunk_size_bytes = 1024 * 1024;
  std::chrono::nanoseconds chunk_duration{std::chrono::seconds(1)};
  uint64_t split_max_bytes = 0;                    // 0: no split by size
  std::chrono::nanoseconds split_max_duration{0};  // 0: no split by duration
  size_t queue_capacity = 65536;                   // samples between the DDS threads and the writer thread
  // The recorder's DDS readers keep all samples (KEEP_ALL), up to this many unread ones per vehicle (instance)
  // of a topic: a bound set here, not Fast DDS's default. A keep-last reader history (the topics' own,
  // 8 on the streams, right for a live consumer) would overwrite a sample the recorder has not taken yet, and
  // Fast DDS counts such an overwrite nowhere; a full keep-all history instead refuses the sample, which a
  // reliable writer then resends. Memory bound: this x vehicles x sample size per topic, allocated as it is used.
  int32_t reader_max_samples = 65536;
  mcap::SyncPolicy sync = mcap::SyncPolicy::kNone;

  bool split() const { return split_max_bytes > 0 || split_max_duration.count() > 0; }
};

// Reads root["recorder"] (absent: defaults). Include/exclude patterns must be valid and each must select at
// least one catalog topic: a pattern that selects nothing is a typo that would silently record less.
RecorderConfig read_config(const config::Node& root, const std::vector<std::string>& catalog_topics);

// Expands the placeholders of the file name pattern; throws std::invalid_argument for an unknown one or a
// result that is not a plain file name.
std::string expand_file_name(const std::string& pattern, std::chrono::system_clock::time_point when,
                             const std::string& host, int domain, int pid);

mcap::Compression parse_compression(const std::string& word);  // zstd | lz4 | none

}  // namespace vdt::recorder
