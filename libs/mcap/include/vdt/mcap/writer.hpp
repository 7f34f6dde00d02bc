#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "vdt/mcap/record_writer.hpp"
#include "vdt/mcap/records.hpp"

namespace vdt::mcap {

// What happens to a closed chunk once it has been handed to the operating system.
enum class SyncPolicy {
  kNone,       // write(2) only: survives a crash of the process (kill -9), not a power loss
  kFdatasync,  // write(2) then fdatasync(2) per closed chunk: survives a power loss, costs a disk flush
};

struct WriterOptions {
  std::string profile;  // Header profile, e.g. "" or "ros2"; free-form
  std::string library = "vdt-mcap 0.1";
  Compression compression = Compression::kZstd;
  int compression_level = 1;  // zstd level (1 fast ... 19 small) or LZ4 frame level (0 fast ... 12)
  // A chunk is closed (compressed, written, indexed) as soon as one of these is reached.
  std::uint64_t chunk_size = 1024 * 1024;  // bytes of uncompressed records
  // Span of log_time inside one chunk: with it, a crash loses at most this much recorded time.
  std::chrono::nanoseconds max_chunk_duration = std::chrono::seconds(1);
  // Wall-clock age of the open chunk, measured from its first message; checked at every write() and
  // poll(). A recorder whose topics may fall silent calls poll() from a timer so the last data still
  // reaches the disk within this time.
  std::chrono::nanoseconds max_chunk_wall_duration = std::chrono::seconds(1);
  SyncPolicy sync = SyncPolicy::kNone;
  bool write_summary = true;  // summary section (schemas, channels, statistics, indexes) at close()
  bool chunk_crc = true;      // CRC-32 of each chunk's uncompressed records
  // Source of wall time for max_chunk_wall_duration; tests inject a manual clock.
  std::function<std::chrono::steady_clock::time_point()> clock;
};

// What the writer has put into its file so far (closed chunks and records written outside chunks).
struct WriterStats {
  std::uint64_t messages = 0;            // messages accepted, open chunk included
  std::uint64_t chunks = 0;              // chunks written
  std::uint64_t bytes_written = 0;       // bytes handed to the operating system
  std::uint64_t open_chunk_bytes = 0;    // uncompressed bytes waiting in the open chunk
  std::uint64_t message_start_time = 0;  // 0 when no message was written
  std::uint64_t message_end_time = 0;
};

// Writes one MCAP file: Header, Schema/Channel records (in the data section, each written the moment it
// is added so a cut file still names every channel of its complete chunks), Messages in compressed
// chunks each followed by its MessageIndex records, Metadata and Attachments, then at close() DataEnd
// (with the CRC of the whole data section), the summary section and the Footer.
// Nothing is buffered outside the open chunk: a file cut at any byte loses at most that chunk.
class Writer final : public RecordWriter {
 public:
  Writer(const std::string& path, WriterOptions options);
  ~Writer() override;  // closes the file if close() was not called; errors are swallowed there, call close()
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;

  // Returns the new schema's id (1, 2, ... in call order).
  std::uint16_t add_schema(std::string_view name, std::string_view encoding,
                           std::span<const std::uint8_t> data);
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view text) override;
  // schema_id 0 means "no schema". Returns the new channel's id (1, 2, ... in call order).
  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic,
                            std::string_view message_encoding, const KeyValueMap& metadata = {}) override;

  // sequence: the publisher's counter when known; otherwise the writer numbers each channel 1, 2, ...
  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
             std::span<const std::uint8_t> data, std::optional<std::uint32_t> sequence = std::nullopt) override;
  void write_metadata(const Metadata& metadata) override;
  void write_attachment(const Attachment& attachment);

  // Closes the open chunk if it is older (wall clock) than max_chunk_wall_duration. Cheap; call it often.
  void poll() override;
  // Closes the open chunk now (if it holds anything) and applies the sync policy.
  void flush() override;
  // Flushes, writes DataEnd, summary and Footer, and closes the file. Further calls do nothing.
  void close() override;

  const std::string& path() const;
  WriterStats stats() const;
  bool is_open() const;
  std::filesystem::path current_path() const override { return path(); }
  std::vector<std::filesystem::path> closed_files() const override;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdt::mcap
