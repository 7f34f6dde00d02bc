#pragma once
// What a recorder writes to, whatever the files underneath (rosbag2's BaseWriteInterface seam): one MCAP file
// (Writer) or a sequence of complete files split by size or duration (RollingWriter). The recorder sees only
// this; splitting is decided above the storage, inside RollingWriter, as rosbag2's SequentialWriter does.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "vdt/mcap/records.hpp"

namespace vdt::mcap {

class RecordWriter {
 public:
  virtual ~RecordWriter() = default;

  virtual std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view text) = 0;
  virtual std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                                    std::string_view message_encoding, const KeyValueMap& metadata) = 0;
  // sequence: nullopt numbers the channel's messages 1, 2, ...
  virtual void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                     std::span<const std::uint8_t> data, std::optional<std::uint32_t> sequence) = 0;
  virtual void write_metadata(const Metadata& metadata) = 0;
  // Closes the open chunk once its wall-clock age passes the limit (call it from a timer).
  virtual void poll() = 0;
  virtual void flush() = 0;
  // Finishes every file (summary, footer). Idempotent.
  virtual void close() = 0;

  // The file being written now (the last one after close()).
  [[nodiscard]] virtual std::filesystem::path current_path() const = 0;
  // Every file finished so far, in order.
  [[nodiscard]] virtual std::vector<std::filesystem::path> closed_files() const = 0;
};

}  // namespace vdt::mcap
