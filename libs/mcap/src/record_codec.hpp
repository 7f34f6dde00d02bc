#pragma once

// Encoding and decoding of individual MCAP records (layouts from the MCAP specification, major version 0).

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "byte_io.hpp"
#include "vdt/mcap/records.hpp"

namespace vdt::mcap::detail {

inline constexpr std::uint64_t kRecordPrefix = 9;  // opcode (1) + content length (8)

// ---- encoding (appends one whole record, opcode and length included) ----
void encode_header(Bytes& out, const Header& h);
void encode_schema(Bytes& out, const Schema& s);
void encode_channel(Bytes& out, const Channel& c);
void encode_message(Bytes& out, std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                    std::uint64_t publish_time, std::span<const std::uint8_t> data);
void encode_metadata(Bytes& out, const Metadata& m);
void encode_attachment(Bytes& out, const Attachment& a);
void encode_message_index(Bytes& out, std::uint16_t channel_id,
                          const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries);
void encode_chunk_index(Bytes& out, const ChunkIndex& c);
void encode_statistics(Bytes& out, const Statistics& s);
void encode_metadata_index(Bytes& out, std::uint64_t offset, std::uint64_t length, const std::string& name);
struct AttachmentIndexEntry {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
};
void encode_attachment_index(Bytes& out, const AttachmentIndexEntry& a);
void encode_summary_offset(Bytes& out, const SummaryOffset& s);
void encode_data_end(Bytes& out, std::uint32_t data_crc);
void encode_footer(Bytes& out, const Footer& f);

// ---- framing ----
struct RecordView {
  std::uint8_t opcode = 0;
  std::uint64_t offset = 0;  // absolute offset of the opcode byte
  std::span<const std::uint8_t> content;
  std::uint64_t total_size() const { return kRecordPrefix + content.size(); }
};

// Reads the next record's prefix and content from r; throws kTruncated if it does not fit.
RecordView next_record(ByteReader& r);

// ---- decoding (of a record's content) ----
struct ChunkView {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::span<const std::uint8_t> records;  // compressed payload
  std::uint64_t records_offset = 0;       // absolute file offset of the payload
};

struct MessageRecordView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::span<const std::uint8_t> data;
};

struct MetadataIndexView {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};

struct AttachmentIndexView {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
};

// Each takes a reader positioned on the record content, i.e. ByteReader(view.content, file, view.offset + 9).
Header decode_header(ByteReader& r);
Schema decode_schema(ByteReader& r);
Channel decode_channel(ByteReader& r);
MessageRecordView decode_message(ByteReader& r);
ChunkView decode_chunk(ByteReader& r);
ChunkIndex decode_chunk_index(ByteReader& r);
Statistics decode_statistics(ByteReader& r);
Metadata decode_metadata(ByteReader& r);
// Checks the attachment CRC when validate_crc and the stored CRC is non-zero.
Attachment decode_attachment(ByteReader& r, bool validate_crc);
MetadataIndexView decode_metadata_index(ByteReader& r);
AttachmentIndexView decode_attachment_index(ByteReader& r);
SummaryOffset decode_summary_offset(ByteReader& r);
Footer decode_footer(ByteReader& r);
std::uint32_t decode_data_end(ByteReader& r);

// Reader over a record's content whose offsets are reported relative to the file.
inline ByteReader content_reader(const RecordView& v, const std::string& file) {
  return ByteReader(v.content, file, v.offset + kRecordPrefix);
}

}  // namespace vdt::mcap::detail
