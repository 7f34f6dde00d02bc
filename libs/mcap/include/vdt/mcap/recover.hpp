#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "vdt/mcap/records.hpp"
#include "vdt/mcap/writer.hpp"

namespace vdt::mcap {

struct TimeRange {
  std::uint64_t start = 0;
  std::uint64_t end = 0;
};

struct RecoveryReport {
  std::uint64_t input_bytes = 0;
  std::uint64_t bytes_kept = 0;  // input bytes whose content reached the output (records kept whole)
  std::uint64_t bytes_lost = 0;  // dropped chunks, cut records and anything after the first unreadable byte
  std::uint64_t messages_kept = 0;
  // Messages known to be in dropped chunks: counted from what could still be decompressed, so a lower bound
  // when a chunk was cut inside its compressed data.
  std::uint64_t messages_lost = 0;
  std::uint64_t chunks_kept = 0;
  std::uint64_t chunks_dropped = 0;  // CRC mismatch, cut, or not decodable
  std::uint64_t schemas = 0;
  std::uint64_t channels = 0;
  std::uint64_t metadata_kept = 0;
  std::uint64_t attachments_kept = 0;
  std::optional<TimeRange> kept_time;  // log_time range of the messages kept
  std::optional<TimeRange> lost_time;  // log_time range named by the headers of dropped chunks, if readable
  bool input_was_complete = false;     // the input ended with DataEnd (or Footer) and magic
  std::string stop_reason;             // why the scan stopped before the end, empty if it did not
};

struct RecoverOptions {
  // Output writer settings; its compression defaults to the first compressed chunk seen in the input.
  std::optional<WriterOptions> writer;
};

// Reads `input` record by record from the start, keeps every record that is whole and whose CRC holds
// (complete chunks, schemas, channels, metadata, attachments, messages outside chunks), drops chunks that
// are cut or fail their CRC, and writes the kept content to `output` as a new indexed, summarised file.
// Throws McapError only if `input` cannot be opened or does not start with the MCAP magic.
RecoveryReport recover(const std::string& input, const std::string& output,
                       const RecoverOptions& options = {});

}  // namespace vdt::mcap
