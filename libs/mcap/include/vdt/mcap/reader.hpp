#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vdt/mcap/records.hpp"

namespace vdt::mcap {

struct ReadOptions {
  bool validate_crcs = true;  // chunk CRCs on every read; summary CRC when the file is opened
  // Refuse chunks that claim more uncompressed bytes than this (guards against absurd sizes in bad files).
  std::uint64_t max_chunk_uncompressed = 1ull << 31;
};

struct MessageFilter {
  std::set<std::string> topics;                                        // empty: every topic
  std::uint64_t start_time = 0;                                        // inclusive
  std::uint64_t end_time = std::numeric_limits<std::uint64_t>::max();  // inclusive
};

// Reads a complete MCAP file (ending in Footer and magic). Files with a summary section are read through
// their chunk and message indexes; files without one are scanned record by record. A file that was cut
// (no footer) is rejected with ErrorKind::kTruncated: give it to recover() first.
class Reader {
 public:
  explicit Reader(const std::string& path, ReadOptions options = {});
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;

  const std::string& path() const;
  const Header& header() const;
  bool has_summary() const;
  const std::map<std::uint16_t, Schema>& schemas() const;
  const std::map<std::uint16_t, Channel>& channels() const;
  // From the file's Statistics record when present, else computed by scanning the data section.
  const Statistics& statistics() const;
  const std::vector<ChunkIndex>& chunk_indexes() const;  // empty without a summary
  std::vector<Metadata> metadata() const;
  std::vector<Attachment> attachments() const;  // attachment CRCs are checked when validate_crcs

  // Calls on_message for each message accepted by filter in log_time order (ties: file order).
  void for_each_message(const MessageFilter& filter,
                        const std::function<void(const MessageView&)>& on_message) const;
  std::vector<Message> read_messages(const MessageFilter& filter = {}) const;

  // Scans every byte of the data section: data-section CRC, every chunk's CRC, every attachment's CRC,
  // and that each chunk index points at a chunk with the same times and sizes. Throws on the first fault.
  void verify() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vdt::mcap
