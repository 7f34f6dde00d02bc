#include "vdt/mcap/writer.hpp"

#include <zstd.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "byte_io.hpp"
#include "compression.hpp"
#include "file_io.hpp"
#include "record_codec.hpp"
#include "vdt/mcap/crc32.hpp"
#include "vdt/mcap/error.hpp"

namespace vdt::mcap {

using detail::ByteWriter;

namespace {

void check_options(const std::string& path, const WriterOptions& o) {
  auto bad = [&](const std::string& why) { throw McapError(ErrorKind::kInvalidArgument, path, 0, why); };
  if (o.chunk_size == 0) bad("chunk_size must be > 0");
  if (o.max_chunk_duration.count() <= 0) bad("max_chunk_duration must be > 0");
  if (o.max_chunk_wall_duration.count() <= 0) bad("max_chunk_wall_duration must be > 0");
  if (o.compression == Compression::kZstd &&
      (o.compression_level < ZSTD_minCLevel() || o.compression_level > ZSTD_maxCLevel()))
    bad("zstd compression_level " + std::to_string(o.compression_level) + " outside [" +
        std::to_string(ZSTD_minCLevel()) + ", " + std::to_string(ZSTD_maxCLevel()) + "]");
  if (o.compression == Compression::kLz4 && (o.compression_level < 0 || o.compression_level > 12))
    bad("lz4 compression_level " + std::to_string(o.compression_level) + " outside [0, 12]");
}

struct IndexedRecord {
  std::uint64_t offset;
  std::uint64_t length;
};

}  // namespace

class Writer::Impl {
 public:
  Impl(const std::string& path, WriterOptions options)
      : opt_(std::move(options)), file_(path), compressor_(opt_.compression, opt_.compression_level) {
    if (!opt_.clock) opt_.clock = [] { return std::chrono::steady_clock::now(); };
    chunk_records_.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(opt_.chunk_size, 64u << 20)) +
                           4096);
    Bytes b(kMagic.begin(), kMagic.end());
    detail::encode_header(b, Header{opt_.profile, opt_.library});
    emit(b);
    if (opt_.sync == SyncPolicy::kFdatasync) file_.datasync();
  }

  std::uint16_t add_schema(std::string_view name, std::string_view encoding,
                           std::span<const std::uint8_t> data) {
    if (schemas_.size() >= 0xFFFF) fail(ErrorKind::kInvalidArgument, "more than 65535 schemas");
    Schema s;
    s.id = static_cast<std::uint16_t>(schemas_.size() + 1);
    s.name = name;
    s.encoding = encoding;
    s.data.assign(data.begin(), data.end());
    Bytes b;
    detail::encode_schema(b, s);
    emit(b);
    schemas_.push_back(std::move(s));
    return schemas_.back().id;
  }

  std::uint16_t add_channel(std::uint16_t schema_id, std::string_view topic, std::string_view encoding,
                            const KeyValueMap& metadata) {
    if (schema_id > schemas_.size())
      fail(ErrorKind::kInvalidArgument,
           "channel '" + std::string(topic) + "' names unknown schema id " + std::to_string(schema_id));
    if (channels_.size() >= 0xFFFE) fail(ErrorKind::kInvalidArgument, "more than 65534 channels");
    Channel c;
    c.id = static_cast<std::uint16_t>(channels_.size() + 1);  // 0 left unused: some tools treat it as "none"
    c.schema_id = schema_id;
    c.topic = topic;
    c.message_encoding = encoding;
    c.metadata = metadata;
    Bytes b;
    detail::encode_channel(b, c);
    emit(b);
    channels_.push_back(std::move(c));
    next_sequence_.push_back(0);
    channel_counts_.push_back(0);
    index_by_channel_.emplace_back();
    return channels_.back().id;
  }

  void write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
             std::span<const std::uint8_t> data, std::optional<std::uint32_t> sequence) {
    if (channel_id == 0 || channel_id > channels_.size())
      fail(ErrorKind::kInvalidArgument, "message on unknown channel id " + std::to_string(channel_id));
    const std::size_t ch = channel_id - 1u;
    const std::uint32_t seq = sequence ? *sequence : ++next_sequence_[ch];
    const auto max_span = static_cast<std::uint64_t>(opt_.max_chunk_duration.count());
    // A message that would stretch the open chunk past max_chunk_duration (out-of-order or after a gap)
    // starts a new chunk instead, so no chunk ever spans more than the limit.
    if (!chunk_records_.empty() &&
        std::max(chunk_end_, log_time) - std::min(chunk_start_, log_time) > max_span)
      close_chunk();
    if (chunk_records_.empty()) {
      chunk_opened_ = opt_.clock();
      chunk_start_ = chunk_end_ = log_time;
    } else {
      chunk_start_ = std::min(chunk_start_, log_time);
      chunk_end_ = std::max(chunk_end_, log_time);
    }
    auto& entries = index_by_channel_[ch];
    if (entries.empty()) touched_.push_back(channel_id);
    entries.emplace_back(log_time, chunk_records_.size());
    detail::encode_message(chunk_records_, channel_id, seq, log_time, publish_time, data);

    if (stats_.messages == 0) {
      stats_.message_start_time = stats_.message_end_time = log_time;
    } else {
      stats_.message_start_time = std::min(stats_.message_start_time, log_time);
      stats_.message_end_time = std::max(stats_.message_end_time, log_time);
    }
    ++stats_.messages;
    ++channel_counts_[ch];

    if (chunk_records_.size() >= opt_.chunk_size || chunk_end_ - chunk_start_ >= max_span ||
        opt_.clock() - chunk_opened_ >= opt_.max_chunk_wall_duration)
      close_chunk();
  }

  void write_metadata(const Metadata& m) {
    Bytes b;
    detail::encode_metadata(b, m);
    metadata_index_.emplace_back(IndexedRecord{file_.bytes_written(), b.size()}, m.name);
    emit(b);
  }

  void write_attachment(const Attachment& a) {
    Bytes b;
    detail::encode_attachment(b, a);
    attachment_index_.push_back(detail::AttachmentIndexEntry{
        file_.bytes_written(), b.size(), a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
    emit(b);
  }

  void poll() {
    if (!chunk_records_.empty() && opt_.clock() - chunk_opened_ >= opt_.max_chunk_wall_duration)
      close_chunk();
  }

  void flush() { close_chunk(); }

  void close() {
    close_chunk();
    Bytes tail;
    detail::encode_data_end(tail, data_crc_.value());
    file_.write_all(tail);
    if (opt_.write_summary) {
      write_summary_and_footer();
    } else {
      Bytes f;
      detail::encode_footer(f, Footer{});
      f.insert(f.end(), kMagic.begin(), kMagic.end());
      file_.write_all(f);
    }
    if (opt_.sync == SyncPolicy::kFdatasync) file_.datasync();
    file_.close();
  }

  bool is_open() const { return file_.is_open(); }
  const std::string& path() const { return file_.path(); }

  WriterStats stats() const {
    WriterStats s = stats_;
    s.bytes_written = file_.bytes_written();
    s.open_chunk_bytes = chunk_records_.size();
    s.chunks = chunk_indexes_.size();
    return s;
  }

 private:
  [[noreturn]] void fail(ErrorKind kind, const std::string& why) const {
    throw McapError(kind, file_.path(), file_.bytes_written(), why);
  }

  // Everything before DataEnd goes through here so the data-section CRC covers it.
  void emit(std::span<const std::uint8_t> bytes) {
    file_.write_all(bytes);
    data_crc_.update(bytes);
  }

  void close_chunk() {
    if (chunk_records_.empty()) return;
    const std::uint32_t crc = opt_.chunk_crc ? crc32(chunk_records_) : 0u;
    const std::string_view compression = compression_name(opt_.compression);

    out_.clear();
    ByteWriter w(out_);
    const std::size_t length_at = w.begin_record(Opcode::kChunk);
    w.u64(chunk_start_);
    w.u64(chunk_end_);
    w.u64(chunk_records_.size());
    w.u32(crc);
    w.string(compression);
    const std::size_t records_len_at = w.size();
    w.u64(0);
    const std::size_t compressed = compressor_.compress(chunk_records_, out_);
    w.patch_u64(records_len_at, compressed);
    w.end_record(length_at);

    ChunkIndex idx;
    idx.message_start_time = chunk_start_;
    idx.message_end_time = chunk_end_;
    idx.chunk_start_offset = file_.bytes_written();
    idx.chunk_length = out_.size();
    idx.compression = compression;
    idx.compressed_size = compressed;
    idx.uncompressed_size = chunk_records_.size();

    // Index entries sorted by log time so readers can binary-search and merge without re-sorting.
    std::sort(touched_.begin(), touched_.end());
    const std::size_t indexes_at = out_.size();
    for (const std::uint16_t id : touched_) {
      auto& entries = index_by_channel_[id - 1u];
      std::sort(entries.begin(), entries.end());
      idx.message_index_offsets[id] = idx.chunk_start_offset + out_.size();
      detail::encode_message_index(out_, id, entries);
      entries.clear();
    }
    idx.message_index_length = out_.size() - indexes_at;
    touched_.clear();

    emit(out_);
    if (opt_.sync == SyncPolicy::kFdatasync) file_.datasync();
    chunk_indexes_.push_back(std::move(idx));
    chunk_records_.clear();
  }

  void write_summary_and_footer() {
    const std::uint64_t summary_start = file_.bytes_written();
    Bytes s;
    std::vector<SummaryOffset> groups;
    auto group = [&](Opcode op, auto&& body) {
      const std::size_t at = s.size();
      body();
      if (s.size() > at) groups.push_back(SummaryOffset{op, summary_start + at, s.size() - at});
    };
    group(Opcode::kSchema, [&] {
      for (const auto& x : schemas_) detail::encode_schema(s, x);
    });
    group(Opcode::kChannel, [&] {
      for (const auto& x : channels_) detail::encode_channel(s, x);
    });
    group(Opcode::kStatistics, [&] {
      Statistics st;
      st.message_count = stats_.messages;
      st.schema_count = static_cast<std::uint16_t>(schemas_.size());
      st.channel_count = static_cast<std::uint32_t>(channels_.size());
      st.attachment_count = static_cast<std::uint32_t>(attachment_index_.size());
      st.metadata_count = static_cast<std::uint32_t>(metadata_index_.size());
      st.chunk_count = static_cast<std::uint32_t>(chunk_indexes_.size());
      st.message_start_time = stats_.message_start_time;
      st.message_end_time = stats_.message_end_time;
      for (std::size_t i = 0; i < channels_.size(); ++i)
        st.channel_message_counts[channels_[i].id] = channel_counts_[i];
      detail::encode_statistics(s, st);
    });
    group(Opcode::kChunkIndex, [&] {
      for (const auto& x : chunk_indexes_) detail::encode_chunk_index(s, x);
    });
    group(Opcode::kAttachmentIndex, [&] {
      for (const auto& x : attachment_index_) detail::encode_attachment_index(s, x);
    });
    group(Opcode::kMetadataIndex, [&] {
      for (const auto& [r, name] : metadata_index_)
        detail::encode_metadata_index(s, r.offset, r.length, name);
    });
    const std::uint64_t summary_offset_start = summary_start + s.size();
    for (const auto& g : groups) detail::encode_summary_offset(s, g);

    Footer f{summary_start, summary_offset_start, 0};
    Bytes footer;
    detail::encode_footer(footer, f);
    // The summary CRC runs from the first summary byte through the footer's summary_offset_start field.
    Crc32 c;
    c.update(s);
    c.update(std::span<const std::uint8_t>(footer).first(detail::kRecordPrefix + 16));
    f.summary_crc = c.value();
    footer.clear();
    detail::encode_footer(footer, f);
    s.insert(s.end(), footer.begin(), footer.end());
    s.insert(s.end(), kMagic.begin(), kMagic.end());
    file_.write_all(s);
  }

  WriterOptions opt_;
  detail::OutputFile file_;
  detail::ChunkCompressor compressor_;
  Crc32 data_crc_;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;  // channels_[id - 1]
  std::vector<std::uint32_t> next_sequence_;
  std::vector<std::uint64_t> channel_counts_;

  Bytes chunk_records_;
  std::uint64_t chunk_start_ = 0;
  std::uint64_t chunk_end_ = 0;
  std::chrono::steady_clock::time_point chunk_opened_{};
  std::vector<std::vector<std::pair<std::uint64_t, std::uint64_t>>> index_by_channel_;
  std::vector<std::uint16_t> touched_;
  Bytes out_;

  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<std::pair<IndexedRecord, std::string>> metadata_index_;
  std::vector<detail::AttachmentIndexEntry> attachment_index_;
  WriterStats stats_;
};

Writer::Writer(const std::string& path, WriterOptions options) {
  check_options(path, options);
  impl_ = std::make_unique<Impl>(path, std::move(options));
}

Writer::~Writer() {
  if (impl_ && impl_->is_open()) {
    try {
      impl_->close();
    } catch (...) {
      // A destructor must not throw; callers that need to know call close() themselves.
    }
  }
}

Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&&) noexcept = default;

std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding,
                                 std::span<const std::uint8_t> data) {
  return impl_->add_schema(name, encoding, data);
}
std::uint16_t Writer::add_schema(std::string_view name, std::string_view encoding, std::string_view text) {
  return impl_->add_schema(name, encoding, detail::as_bytes(text));
}
std::uint16_t Writer::add_channel(std::uint16_t schema_id, std::string_view topic,
                                  std::string_view message_encoding, const KeyValueMap& metadata) {
  return impl_->add_channel(schema_id, topic, message_encoding, metadata);
}
void Writer::write(std::uint16_t channel_id, std::uint64_t log_time, std::uint64_t publish_time,
                   std::span<const std::uint8_t> data, std::optional<std::uint32_t> sequence) {
  impl_->write(channel_id, log_time, publish_time, data, sequence);
}
void Writer::write_metadata(const Metadata& metadata) {
  impl_->write_metadata(metadata);
}
void Writer::write_attachment(const Attachment& attachment) {
  impl_->write_attachment(attachment);
}
void Writer::poll() {
  impl_->poll();
}
void Writer::flush() {
  impl_->flush();
}
void Writer::close() {
  if (impl_ && impl_->is_open()) impl_->close();
}
const std::string& Writer::path() const {
  return impl_->path();
}
WriterStats Writer::stats() const {
  return impl_->stats();
}
bool Writer::is_open() const {
  return impl_ && impl_->is_open();
}
std::vector<std::filesystem::path> Writer::closed_files() const {
  if (!impl_ || impl_->is_open()) return {};
  return {impl_->path()};
}

std::string_view compression_name(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "";
}

}  // namespace vdt::mcap
