#include "chunk_codec.hpp"

#include "vdt/mcap/crc32.hpp"
#include "vdt/mcap/error.hpp"

namespace vdt::mcap::detail {

void load_chunk(ChunkDecompressor& d, const ChunkView& chunk, const std::string& file,
                std::uint64_t chunk_offset, bool validate_crc, std::uint64_t max_uncompressed, Bytes& out) {
  if (chunk.uncompressed_size > max_uncompressed)
    throw McapError(ErrorKind::kMalformed, file, chunk_offset,
                    "chunk claims " + std::to_string(chunk.uncompressed_size) +
                        " uncompressed bytes, limit is " + std::to_string(max_uncompressed));
  d.decompress(chunk.compression, chunk.records, chunk.uncompressed_size, out, file, chunk_offset);
  if (validate_crc && chunk.uncompressed_crc != 0) {
    const std::uint32_t actual = crc32(out);
    if (actual != chunk.uncompressed_crc)
      throw McapError(
          ErrorKind::kCrcMismatch, file, chunk_offset,
          "chunk CRC " + std::to_string(actual) + " != stored " + std::to_string(chunk.uncompressed_crc));
  }
}

void for_each_chunk_record(std::span<const std::uint8_t> records, const std::string& label,
                           const std::function<void(const RecordView&)>& on_record) {
  ByteReader r(records, label, 0);
  while (r.remaining() > 0) on_record(next_record(r));
}

bool scan_records(const InputFile& file, std::uint64_t begin, std::uint64_t end, Crc32* crc,
                  const std::function<void(const RecordView&)>& on_record) {
  std::uint64_t at = begin;
  std::uint8_t prefix[kRecordPrefix];
  Bytes content;
  while (at < end) {
    if (end - at < kRecordPrefix)
      throw McapError(ErrorKind::kTruncated, file.path(), at,
                      "record prefix needs 9 bytes, " + std::to_string(end - at) + " left");
    file.read_exact(at, prefix, "record prefix");
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(prefix[1 + i]) << (8 * i);
    if (length > end - at - kRecordPrefix)
      throw McapError(ErrorKind::kTruncated, file.path(), at,
                      "record (opcode " + std::to_string(prefix[0]) + ") of " + std::to_string(length) +
                          " bytes runs past the end of its section (" +
                          std::to_string(end - at - kRecordPrefix) + " left)");
    content.resize(static_cast<std::size_t>(length));
    file.read_exact(at + kRecordPrefix, content, "record content");
    // The data-section CRC stops before the DataEnd record itself.
    if (crc && prefix[0] != static_cast<std::uint8_t>(Opcode::kDataEnd)) {
      crc->update(prefix);
      crc->update(content);
    }
    RecordView v;
    v.opcode = prefix[0];
    v.offset = at;
    v.content = content;
    on_record(v);
    at += kRecordPrefix + length;
    if (v.opcode == static_cast<std::uint8_t>(Opcode::kDataEnd)) return true;
  }
  return false;
}

}  // namespace vdt::mcap::detail
