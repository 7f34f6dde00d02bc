#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "vdt/mcap/records.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::mcap {

struct RollingOptions {
  std::filesystem::path directory;
  std::string base_name = "recording";  // files are <base_name>_0001.mcap, <base_name>_0002.mcap, ...
  std::uint64_t max_file_bytes = 0;     // 0: no size limit; else split once a file reaches this size
  std::chrono::nanoseconds max_file_duration{0};  // 0: no limit; else split when log_time spans this much
  WriterOptions writer;
};

struct ClosedFile {
  std::filesystem::path path;
  std::uint32_t index = 0;  // 1 for <base>_0001.mcap
  WriterStats stats;
};

// A Writer that starts a new file when the current one grows past max_file_bytes or its messages span
// max_file_duration of log time. Every file is a complete MCAP file on its own: the schemas, channels
// (same ids in every file) and metadata records given so far are repeated at the start of each new file.
// on_closed is called after each file has been finished (footer written), from the writing thread.
class RollingWriter final : public RecordWriter {
 public:
  using ClosedCallback = std::function<void(const ClosedFile&)>;

  RollingWriter(RollingOptions options, ClosedCallback on_closed = {});
  ~RollingWriter() override;
  RollingWriter(const RollingWriter&) = delete;
  RollingWriter& operator=(const RollingWriter&) = delete;

  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view text) override;
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const KeyValueMap& metadata = {}) override;
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
             std::span<const std::uint8_t> data, std::optional<std::uint32_t> sequence = std::nullopt) override;
  // Written to the current file and repeated in every later one (run information, vehicle, operator).
  void write_metadata(const Metadata& metadata) override;
  void poll() override;
  void flush() override;
  void close() override;

  std::filesystem::path current_path() const override;
  std::vector<std::filesystem::path> closed_files() const override;
  std::uint32_t file_count() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdt::mcap
