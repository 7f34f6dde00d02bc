#pragma once

// Shared by the reader and recovery: turning a Chunk record back into its inner records, and walking the
// top-level records of a file's data section.

#include <cstdint>
#include <functional>
#include <span>
#include <string>

#include "compression.hpp"
#include "file_io.hpp"
#include "record_codec.hpp"
#include "vdt/mcap/crc32.hpp"

namespace vdt::mcap::detail {

// Decompresses the chunk into `out` and, when validate_crc and the stored CRC is non-zero, checks it.
// Throws McapError naming `file` and `chunk_offset` (kUnknownCompression, kMalformed, kCrcMismatch).
void load_chunk(ChunkDecompressor& d, const ChunkView& chunk, const std::string& file,
                std::uint64_t chunk_offset, bool validate_crc, std::uint64_t max_uncompressed, Bytes& out);

// Calls on_record for each record inside decompressed chunk data; RecordView::offset is the offset inside
// the uncompressed data (what MessageIndex entries point at). Throws kTruncated if a record is cut.
void for_each_chunk_record(std::span<const std::uint8_t> records, const std::string& label,
                           const std::function<void(const RecordView&)>& on_record);

// Walks the top-level records in [begin, end) of `file`, feeding every byte before DataEnd to crc when given.
// Stops after a DataEnd record (returned true) or at `end` (returns false). Throws kTruncated for a record
// that runs past `end`.
bool scan_records(const InputFile& file, std::uint64_t begin, std::uint64_t end, Crc32* crc,
                  const std::function<void(const RecordView&)>& on_record);

}  // namespace vdt::mcap::detail
