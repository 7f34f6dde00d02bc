#include "record_codec.hpp"

#include "vdt/mcap/crc32.hpp"

namespace vdt::mcap::detail {

void ByteWriter::string_map(const KeyValueMap& m) {
  const std::size_t at = size();
  u32(0);
  for (const auto& [k, v] : m) {
    string(k);
    string(v);
  }
  const auto n = static_cast<std::uint32_t>(size() - at - 4);
  for (int i = 0; i < 4; ++i)
    out_[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(n >> (8 * i));
}

void ByteWriter::u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m) {
  u32(static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

KeyValueMap ByteReader::string_map(const char* what) {
  const std::uint32_t n = u32();
  const std::uint64_t base = file_offset();
  ByteReader inner(take(n, what), file_, base);
  KeyValueMap m;
  while (inner.remaining() > 0) {
    std::string k = inner.string(what);
    m[std::move(k)] = inner.string(what);
  }
  return m;
}

std::map<std::uint16_t, std::uint64_t> ByteReader::u16_u64_map(const char* what) {
  const std::uint32_t n = u32();
  if (n % 10 != 0)
    fail(ErrorKind::kMalformed,
         std::string(what) + ": map length " + std::to_string(n) + " is not a multiple of 10");
  const std::uint64_t base = file_offset();
  ByteReader inner(take(n, what), file_, base);
  std::map<std::uint16_t, std::uint64_t> m;
  while (inner.remaining() > 0) {
    const std::uint16_t k = inner.u16();
    m[k] = inner.u64();
  }
  return m;
}

void encode_header(Bytes& out, const Header& h) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kHeader);
  w.string(h.profile);
  w.string(h.library);
  w.end_record(at);
}

void encode_schema(Bytes& out, const Schema& s) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kSchema);
  w.u16(s.id);
  w.string(s.name);
  w.string(s.encoding);
  w.bytes32(s.data);
  w.end_record(at);
}

void encode_channel(Bytes& out, const Channel& c) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kChannel);
  w.u16(c.id);
  w.u16(c.schema_id);
  w.string(c.topic);
  w.string(c.message_encoding);
  w.string_map(c.metadata);
  w.end_record(at);
}

void encode_message(Bytes& out, std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                    std::uint64_t publish_time, std::span<const std::uint8_t> data) {
  // The hot path of the recorder: one resize and fixed-position stores instead of per-byte appends.
  constexpr std::size_t kFixed = 2 + 4 + 8 + 8;
  const std::size_t at = out.size();
  out.resize(at + kRecordPrefix + kFixed + data.size());
  std::uint8_t* p = out.data() + at;
  auto put = [&p](std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) *p++ = static_cast<std::uint8_t>(v >> (8 * i));
  };
  put(static_cast<std::uint8_t>(Opcode::kMessage), 1);
  put(kFixed + data.size(), 8);
  put(channel_id, 2);
  put(sequence, 4);
  put(log_time, 8);
  put(publish_time, 8);
  if (!data.empty()) std::memcpy(p, data.data(), data.size());
}

void encode_metadata(Bytes& out, const Metadata& m) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kMetadata);
  w.string(m.name);
  w.string_map(m.metadata);
  w.end_record(at);
}

void encode_attachment(Bytes& out, const Attachment& a) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kAttachment);
  const std::size_t fields_start = w.size();
  w.u64(a.log_time);
  w.u64(a.create_time);
  w.string(a.name);
  w.string(a.media_type);
  w.bytes64(a.data);
  w.u32(crc32(std::span<const std::uint8_t>(out).subspan(fields_start)));
  w.end_record(at);
}

void encode_message_index(Bytes& out, std::uint16_t channel_id,
                          const std::vector<std::pair<std::uint64_t, std::uint64_t>>& entries) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kMessageIndex);
  w.u16(channel_id);
  w.u32(static_cast<std::uint32_t>(entries.size() * 16));
  for (const auto& [t, off] : entries) {
    w.u64(t);
    w.u64(off);
  }
  w.end_record(at);
}

void encode_chunk_index(Bytes& out, const ChunkIndex& c) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kChunkIndex);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.chunk_start_offset);
  w.u64(c.chunk_length);
  w.u16_u64_map(c.message_index_offsets);
  w.u64(c.message_index_length);
  w.string(c.compression);
  w.u64(c.compressed_size);
  w.u64(c.uncompressed_size);
  w.end_record(at);
}

void encode_statistics(Bytes& out, const Statistics& s) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kStatistics);
  w.u64(s.message_count);
  w.u16(s.schema_count);
  w.u32(s.channel_count);
  w.u32(s.attachment_count);
  w.u32(s.metadata_count);
  w.u32(s.chunk_count);
  w.u64(s.message_start_time);
  w.u64(s.message_end_time);
  w.u16_u64_map(s.channel_message_counts);
  w.end_record(at);
}

void encode_metadata_index(Bytes& out, std::uint64_t offset, std::uint64_t length, const std::string& name) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kMetadataIndex);
  w.u64(offset);
  w.u64(length);
  w.string(name);
  w.end_record(at);
}

void encode_attachment_index(Bytes& out, const AttachmentIndexEntry& a) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kAttachmentIndex);
  w.u64(a.offset);
  w.u64(a.length);
  w.u64(a.log_time);
  w.u64(a.create_time);
  w.u64(a.data_size);
  w.string(a.name);
  w.string(a.media_type);
  w.end_record(at);
}

void encode_summary_offset(Bytes& out, const SummaryOffset& s) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kSummaryOffset);
  w.u8(static_cast<std::uint8_t>(s.group_opcode));
  w.u64(s.group_start);
  w.u64(s.group_length);
  w.end_record(at);
}

void encode_data_end(Bytes& out, std::uint32_t data_crc) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kDataEnd);
  w.u32(data_crc);
  w.end_record(at);
}

void encode_footer(Bytes& out, const Footer& f) {
  ByteWriter w(out);
  const auto at = w.begin_record(Opcode::kFooter);
  w.u64(f.summary_start);
  w.u64(f.summary_offset_start);
  w.u32(f.summary_crc);
  w.end_record(at);
}

RecordView next_record(ByteReader& r) {
  RecordView v;
  v.offset = r.file_offset();
  v.opcode = r.u8();
  const std::uint64_t length = r.u64();
  v.content = r.take(length, "record content");
  return v;
}

Header decode_header(ByteReader& r) {
  Header h;
  h.profile = r.string("header profile");
  h.library = r.string("header library");
  return h;
}

Schema decode_schema(ByteReader& r) {
  Schema s;
  s.id = r.u16();
  s.name = r.string("schema name");
  s.encoding = r.string("schema encoding");
  s.data = r.bytes32("schema data");
  return s;
}

Channel decode_channel(ByteReader& r) {
  Channel c;
  c.id = r.u16();
  c.schema_id = r.u16();
  c.topic = r.string("channel topic");
  c.message_encoding = r.string("channel message encoding");
  c.metadata = r.string_map("channel metadata");
  return c;
}

MessageRecordView decode_message(ByteReader& r) {
  MessageRecordView m;
  m.channel_id = r.u16();
  m.sequence = r.u32();
  m.log_time = r.u64();
  m.publish_time = r.u64();
  m.data = r.take(r.remaining(), "message data");
  return m;
}

ChunkView decode_chunk(ByteReader& r) {
  ChunkView c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.uncompressed_size = r.u64();
  c.uncompressed_crc = r.u32();
  c.compression = r.string("chunk compression");
  const std::uint64_t n = r.u64();
  c.records_offset = r.file_offset();
  c.records = r.take(n, "chunk records");
  return c;
}

ChunkIndex decode_chunk_index(ByteReader& r) {
  ChunkIndex c;
  c.message_start_time = r.u64();
  c.message_end_time = r.u64();
  c.chunk_start_offset = r.u64();
  c.chunk_length = r.u64();
  c.message_index_offsets = r.u16_u64_map("chunk index message index offsets");
  c.message_index_length = r.u64();
  c.compression = r.string("chunk index compression");
  c.compressed_size = r.u64();
  c.uncompressed_size = r.u64();
  return c;
}

Statistics decode_statistics(ByteReader& r) {
  Statistics s;
  s.message_count = r.u64();
  s.schema_count = r.u16();
  s.channel_count = r.u32();
  s.attachment_count = r.u32();
  s.metadata_count = r.u32();
  s.chunk_count = r.u32();
  s.message_start_time = r.u64();
  s.message_end_time = r.u64();
  s.channel_message_counts = r.u16_u64_map("statistics channel message counts");
  return s;
}

Metadata decode_metadata(ByteReader& r) {
  Metadata m;
  m.name = r.string("metadata name");
  m.metadata = r.string_map("metadata map");
  return m;
}

Attachment decode_attachment(ByteReader& r, bool validate_crc) {
  const std::uint64_t start = r.file_offset();
  const std::size_t start_pos = r.position();
  Attachment a;
  a.log_time = r.u64();
  a.create_time = r.u64();
  a.name = r.string("attachment name");
  a.media_type = r.string("attachment media type");
  auto data = r.bytes64("attachment data");
  a.data.assign(data.begin(), data.end());
  const auto fields = r.consumed_since(start_pos);
  const std::uint32_t stored = r.u32();
  if (validate_crc && stored != 0) {
    const std::uint32_t actual = crc32(fields);
    if (actual != stored)
      throw McapError(ErrorKind::kCrcMismatch, r.file(), start,
                      "attachment '" + a.name + "' CRC " + std::to_string(actual) + " != stored " +
                          std::to_string(stored));
  }
  return a;
}

MetadataIndexView decode_metadata_index(ByteReader& r) {
  MetadataIndexView m;
  m.offset = r.u64();
  m.length = r.u64();
  m.name = r.string("metadata index name");
  return m;
}

AttachmentIndexView decode_attachment_index(ByteReader& r) {
  AttachmentIndexView a;
  a.offset = r.u64();
  a.length = r.u64();
  return a;
}

SummaryOffset decode_summary_offset(ByteReader& r) {
  SummaryOffset s;
  s.group_opcode = static_cast<Opcode>(r.u8());
  s.group_start = r.u64();
  s.group_length = r.u64();
  return s;
}

Footer decode_footer(ByteReader& r) {
  Footer f;
  f.summary_start = r.u64();
  f.summary_offset_start = r.u64();
  f.summary_crc = r.u32();
  return f;
}

std::uint32_t decode_data_end(ByteReader& r) {
  return r.u32();
}

}  // namespace vdt::mcap::detail
