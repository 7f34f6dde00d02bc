#include "vdt/mcap/reader.hpp"

#include <algorithm>
#include <cstring>
#include <memory>
#include <queue>
#include <tuple>
#include <utility>

#include "chunk_codec.hpp"
#include "compression.hpp"
#include "file_io.hpp"
#include "record_codec.hpp"
#include "vdt/mcap/crc32.hpp"
#include "vdt/mcap/error.hpp"

namespace vdt::mcap {

using detail::ByteReader;
using detail::kRecordPrefix;
using detail::RecordView;

namespace {

constexpr std::uint64_t kFooterRecordSize = kRecordPrefix + 20;
constexpr std::uint8_t op(Opcode o) {
  return static_cast<std::uint8_t>(o);
}

struct RecordRef {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
};

}  // namespace

class Reader::Impl {
 public:
  Impl(const std::string& path, ReadOptions options) : file_(path), opt_(options) {
    const std::uint64_t size = file_.size();
    if (size < kMagic.size())
      fail(ErrorKind::kTruncated, 0, "file of " + std::to_string(size) + " bytes has no MCAP magic");
    std::array<std::uint8_t, 8> magic{};
    file_.read_exact(0, magic, "leading magic");
    if (magic != kMagic)
      fail(ErrorKind::kBadMagic, 0, "file does not start with the MCAP magic 0x89 'MCAP0' CR LF");
    if (size < 2 * kMagic.size() + kRecordPrefix + kFooterRecordSize)
      fail(ErrorKind::kTruncated, size, "file ends before a header, footer and trailing magic fit");
    file_.read_exact(size - kMagic.size(), magic, "trailing magic");
    if (magic != kMagic)
      fail(ErrorKind::kTruncated, size - kMagic.size(),
           "file does not end with the MCAP magic (cut or still being written; recover() salvages it)");

    footer_offset_ = size - kMagic.size() - kFooterRecordSize;
    const Bytes footer_bytes = file_.read(footer_offset_, kFooterRecordSize, "footer");
    {
      ByteReader r(footer_bytes, path, footer_offset_);
      const RecordView v = detail::next_record(r);
      if (v.opcode != op(Opcode::kFooter) || v.content.size() != 20)
        fail(ErrorKind::kMalformed, footer_offset_, "no Footer record before the trailing magic");
      ByteReader c = detail::content_reader(v, path);
      footer_ = detail::decode_footer(c);
    }

    read_header();

    if (footer_.summary_start != 0) {
      read_summary(footer_bytes);
    } else {
      scan_without_summary();
    }
  }

  const std::string& path() const { return file_.path(); }
  const Header& header() const { return header_; }
  bool has_summary() const { return has_summary_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const Statistics& statistics() const { return stats_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }

  std::vector<Metadata> metadata() const {
    std::vector<Metadata> out;
    for (const auto& ref : metadata_refs_) {
      const RecordView v = read_record_at(ref, Opcode::kMetadata, "metadata");
      ByteReader r = detail::content_reader(v, path());
      out.push_back(detail::decode_metadata(r));
    }
    return out;
  }

  std::vector<Attachment> attachments() const {
    std::vector<Attachment> out;
    for (const auto& ref : attachment_refs_) {
      const RecordView v = read_record_at(ref, Opcode::kAttachment, "attachment");
      ByteReader r = detail::content_reader(v, path());
      out.push_back(detail::decode_attachment(r, opt_.validate_crcs));
    }
    return out;
  }

  void for_each_message(const MessageFilter& filter,
                        const std::function<void(const MessageView&)>& fn) const {
    std::vector<bool> wanted = wanted_channels(filter);
    if (has_summary_) {
      indexed_messages(filter, wanted, fn);
    } else {
      linear_messages(filter, wanted, fn);
    }
  }

  void verify() const {
    Crc32 crc;
    crc.update(kMagic);
    std::uint32_t stored_data_crc = 0;
    std::vector<std::tuple<std::uint64_t, std::uint64_t, std::uint64_t, std::uint64_t>>
        chunks;  // offset, len, start, end
    Bytes records;
    std::uint64_t last_chunk_offset = 0;
    Bytes last_chunk_records;
    bool after_chunk = false;
    const bool ended =
        detail::scan_records(file_, kMagic.size(), footer_offset_, &crc, [&](const RecordView& v) {
          ByteReader r = detail::content_reader(v, path());
          if (v.opcode == op(Opcode::kChunk)) {
            const detail::ChunkView c = detail::decode_chunk(r);
            detail::load_chunk(decompressor_, c, path(), v.offset, true, opt_.max_chunk_uncompressed,
                               records);
            chunks.emplace_back(v.offset, v.total_size(), c.message_start_time, c.message_end_time);
            last_chunk_offset = v.offset;
            last_chunk_records.swap(records);
            after_chunk = true;
            return;
          }
          if (v.opcode == op(Opcode::kMessageIndex)) {
            if (!after_chunk)
              fail(ErrorKind::kMalformed, v.offset, "MessageIndex record not directly after a chunk");
            check_message_index(v, last_chunk_offset, last_chunk_records);
            return;
          }
          after_chunk = false;
          if (v.opcode == op(Opcode::kAttachment)) detail::decode_attachment(r, true);
          if (v.opcode == op(Opcode::kDataEnd)) stored_data_crc = detail::decode_data_end(r);
        });
    if (!ended) fail(ErrorKind::kMalformed, footer_offset_, "data section has no DataEnd record");
    if (stored_data_crc != 0 && stored_data_crc != crc.value())
      fail(ErrorKind::kCrcMismatch, 0,
           "data section CRC " + std::to_string(crc.value()) + " != stored " +
               std::to_string(stored_data_crc));
    if (has_summary_) {
      if (chunks.size() != chunk_indexes_.size())
        fail(ErrorKind::kMalformed, footer_.summary_start,
             "summary indexes " + std::to_string(chunk_indexes_.size()) + " chunks, data section holds " +
                 std::to_string(chunks.size()));
      for (const auto& ci : chunk_indexes_) {
        const auto it = std::find_if(chunks.begin(), chunks.end(),
                                     [&](const auto& c) { return std::get<0>(c) == ci.chunk_start_offset; });
        if (it == chunks.end() || std::get<1>(*it) != ci.chunk_length ||
            std::get<2>(*it) != ci.message_start_time || std::get<3>(*it) != ci.message_end_time)
          fail(ErrorKind::kMalformed, ci.chunk_start_offset,
               "chunk index does not match the chunk it points at");
      }
    }
  }

 private:
  [[noreturn]] void fail(ErrorKind kind, std::uint64_t offset, const std::string& why) const {
    throw McapError(kind, file_.path(), offset, why);
  }

  void read_header() {
    std::uint8_t prefix[kRecordPrefix];
    file_.read_exact(kMagic.size(), prefix, "header record prefix");
    if (prefix[0] != op(Opcode::kHeader))
      fail(ErrorKind::kMalformed, kMagic.size(),
           "first record is opcode " + std::to_string(prefix[0]) + ", not Header");
    std::uint64_t length = 0;
    for (int i = 0; i < 8; ++i) length |= static_cast<std::uint64_t>(prefix[1 + i]) << (8 * i);
    if (length > footer_offset_ - kMagic.size() - kRecordPrefix)
      fail(ErrorKind::kTruncated, kMagic.size(), "header record runs past the footer");
    const Bytes content = file_.read(kMagic.size() + kRecordPrefix, length, "header");
    ByteReader r(content, path(), kMagic.size() + kRecordPrefix);
    header_ = detail::decode_header(r);
    data_start_ = kMagic.size() + kRecordPrefix + length;
  }

  void read_summary(const Bytes& footer_bytes) {
    const std::uint64_t start = footer_.summary_start;
    if (start < data_start_ || start > footer_offset_)
      fail(ErrorKind::kMalformed, footer_offset_,
           "footer summary_start " + std::to_string(start) + " outside the file");
    const Bytes summary = file_.read(start, footer_offset_ - start, "summary section");
    if (opt_.validate_crcs && footer_.summary_crc != 0) {
      Crc32 c;
      c.update(summary);
      c.update(std::span<const std::uint8_t>(footer_bytes).first(kRecordPrefix + 16));
      if (c.value() != footer_.summary_crc)
        fail(
            ErrorKind::kCrcMismatch, start,
            "summary CRC " + std::to_string(c.value()) + " != stored " + std::to_string(footer_.summary_crc));
    }
    ByteReader r(summary, path(), start);
    bool have_stats = false;
    while (r.remaining() > 0) {
      const RecordView v = detail::next_record(r);
      ByteReader c = detail::content_reader(v, path());
      switch (static_cast<Opcode>(v.opcode)) {
        case Opcode::kSchema:
          add_schema(detail::decode_schema(c));
          break;
        case Opcode::kChannel:
          add_channel(detail::decode_channel(c), v.offset);
          break;
        case Opcode::kChunkIndex: {
          ChunkIndex ci = detail::decode_chunk_index(c);
          if (ci.chunk_start_offset < data_start_ || ci.chunk_start_offset > start ||
              ci.chunk_length > start - ci.chunk_start_offset)
            fail(ErrorKind::kMalformed, v.offset, "chunk index points outside the data section");
          chunk_indexes_.push_back(std::move(ci));
          break;
        }
        case Opcode::kStatistics:
          stats_ = detail::decode_statistics(c);
          have_stats = true;
          break;
        case Opcode::kMetadataIndex: {
          const auto m = detail::decode_metadata_index(c);
          metadata_refs_.push_back(RecordRef{m.offset, m.length});
          break;
        }
        case Opcode::kAttachmentIndex: {
          const auto a = detail::decode_attachment_index(c);
          attachment_refs_.push_back(RecordRef{a.offset, a.length});
          break;
        }
        default:
          break;  // SummaryOffset and records from later spec versions
      }
    }
    has_summary_ = true;
    if (!have_stats) {
      // No Statistics record: count from the chunk indexes and the data section.
      scan_without_summary();
      has_summary_ = true;
    }
  }

  void add_schema(Schema s) {
    if (s.id == 0) return;  // spec: schema id 0 is invalid and ignored
    schemas_[s.id] = std::move(s);
  }
  void add_channel(Channel c, std::uint64_t offset) {
    if (c.schema_id != 0 && schemas_.find(c.schema_id) == schemas_.end())
      fail(ErrorKind::kMalformed, offset,
           "channel '" + c.topic + "' refers to schema id " + std::to_string(c.schema_id) +
               " defined nowhere before it");
    channels_[c.id] = std::move(c);
  }

  // Without a summary: one pass over the data section to learn schemas, channels and statistics.
  void scan_without_summary() {
    Statistics st;
    Bytes records;
    bool first = true;
    auto count_message = [&](std::uint16_t channel, std::uint64_t t) {
      if (first || t < st.message_start_time) st.message_start_time = t;
      if (first || t > st.message_end_time) st.message_end_time = t;
      first = false;
      ++st.message_count;
      ++st.channel_message_counts[channel];
    };
    metadata_refs_.clear();
    attachment_refs_.clear();
    detail::scan_records(file_, data_start_, footer_offset_, nullptr, [&](const RecordView& v) {
      ByteReader r = detail::content_reader(v, path());
      switch (static_cast<Opcode>(v.opcode)) {
        case Opcode::kSchema:
          add_schema(detail::decode_schema(r));
          break;
        case Opcode::kChannel:
          add_channel(detail::decode_channel(r), v.offset);
          break;
        case Opcode::kMessage: {
          const auto m = detail::decode_message(r);
          count_message(m.channel_id, m.log_time);
          break;
        }
        case Opcode::kChunk: {
          ++st.chunk_count;
          const auto c = detail::decode_chunk(r);
          detail::load_chunk(decompressor_, c, path(), v.offset, opt_.validate_crcs,
                             opt_.max_chunk_uncompressed, records);
          const std::string label = chunk_label(v.offset);
          detail::for_each_chunk_record(records, label, [&](const RecordView& inner) {
            ByteReader ir = detail::content_reader(inner, label);
            if (inner.opcode == op(Opcode::kSchema)) add_schema(detail::decode_schema(ir));
            if (inner.opcode == op(Opcode::kChannel)) add_channel(detail::decode_channel(ir), v.offset);
            if (inner.opcode == op(Opcode::kMessage)) {
              const auto m = detail::decode_message(ir);
              count_message(m.channel_id, m.log_time);
            }
          });
          break;
        }
        case Opcode::kMetadata:
          ++st.metadata_count;
          metadata_refs_.push_back(RecordRef{v.offset, v.total_size()});
          break;
        case Opcode::kAttachment:
          ++st.attachment_count;
          attachment_refs_.push_back(RecordRef{v.offset, v.total_size()});
          break;
        default:
          break;
      }
    });
    st.schema_count = static_cast<std::uint16_t>(schemas_.size());
    st.channel_count = static_cast<std::uint32_t>(channels_.size());
    stats_ = std::move(st);
  }

  std::string chunk_label(std::uint64_t chunk_offset) const {
    return path() + " (inside chunk at " + std::to_string(chunk_offset) + ", uncompressed offset)";
  }

  RecordView read_record_at(const RecordRef& ref, Opcode expected, const char* what) const {
    if (ref.length < kRecordPrefix)
      fail(ErrorKind::kMalformed, ref.offset, std::string(what) + " index length too small");
    scratch_ = file_.read(ref.offset, ref.length, what);
    ByteReader r(scratch_, path(), ref.offset);
    const RecordView v = detail::next_record(r);
    if (v.opcode != op(expected))
      fail(ErrorKind::kMalformed, ref.offset,
           std::string(what) + " index points at opcode " + std::to_string(v.opcode));
    return v;
  }

  std::vector<bool> wanted_channels(const MessageFilter& filter) const {
    const std::uint16_t max_id = channels_.empty() ? 0 : channels_.rbegin()->first;
    std::vector<bool> wanted(static_cast<std::size_t>(max_id) + 1, filter.topics.empty());
    if (!filter.topics.empty())
      for (const auto& [id, c] : channels_)
        if (filter.topics.count(c.topic) > 0) wanted[id] = true;
    return wanted;
  }

  const Channel& channel_of(std::uint16_t id, std::uint64_t offset) const {
    const auto it = channels_.find(id);
    if (it == channels_.end())
      fail(ErrorKind::kMalformed, offset, "message on unknown channel id " + std::to_string(id));
    return it->second;
  }
  const Schema* schema_of(const Channel& c) const {
    const auto it = schemas_.find(c.schema_id);
    return it == schemas_.end() ? nullptr : &it->second;
  }

  static bool accepts(const MessageFilter& f, const std::vector<bool>& wanted, std::uint16_t ch,
                      std::uint64_t t) {
    return ch < wanted.size() && wanted[ch] && t >= f.start_time && t <= f.end_time;
  }

  struct Pending {
    std::uint64_t log_time;
    std::uint64_t chunk_offset;
    std::uint64_t record_offset;
    std::size_t slot;  // which loaded chunk holds the bytes
    detail::MessageRecordView m;
    bool operator>(const Pending& o) const {
      return std::tie(log_time, chunk_offset, record_offset) >
             std::tie(o.log_time, o.chunk_offset, o.record_offset);
    }
  };

  // k-way merge over chunks sorted by start time: a chunk is decompressed only once the merge front
  // reaches its first log time, so memory stays at the few chunks that overlap in time.
  void indexed_messages(const MessageFilter& filter, const std::vector<bool>& wanted,
                        const std::function<void(const MessageView&)>& fn) const {
    std::vector<const ChunkIndex*> chunks;
    for (const auto& ci : chunk_indexes_) {
      if (ci.message_end_time < filter.start_time || ci.message_start_time > filter.end_time) continue;
      bool any = ci.message_index_offsets.empty();
      for (const auto& [ch, off] : ci.message_index_offsets) any = any || (ch < wanted.size() && wanted[ch]);
      if (any) chunks.push_back(&ci);
    }
    std::sort(chunks.begin(), chunks.end(), [](const ChunkIndex* a, const ChunkIndex* b) {
      return std::tie(a->message_start_time, a->chunk_start_offset) <
             std::tie(b->message_start_time, b->chunk_start_offset);
    });

    std::vector<Bytes> slots;
    std::vector<std::size_t> slot_users;
    std::vector<std::size_t> free_slots;
    std::priority_queue<Pending, std::vector<Pending>, std::greater<>> heap;
    std::size_t next = 0;
    Bytes record;

    auto load = [&](const ChunkIndex& ci) {
      record = file_.read(ci.chunk_start_offset, ci.chunk_length, "chunk");
      ByteReader r(record, path(), ci.chunk_start_offset);
      const RecordView v = detail::next_record(r);
      if (v.opcode != op(Opcode::kChunk))
        fail(ErrorKind::kMalformed, ci.chunk_start_offset,
             "chunk index points at opcode " + std::to_string(v.opcode));
      ByteReader c = detail::content_reader(v, path());
      const detail::ChunkView chunk = detail::decode_chunk(c);
      std::size_t slot;
      if (!free_slots.empty()) {
        slot = free_slots.back();
        free_slots.pop_back();
      } else {
        slot = slots.size();
        slots.emplace_back();
        slot_users.push_back(0);
      }
      detail::load_chunk(decompressor_, chunk, path(), ci.chunk_start_offset, opt_.validate_crcs,
                         opt_.max_chunk_uncompressed, slots[slot]);
      std::size_t users = 0;
      const std::string label = chunk_label(ci.chunk_start_offset);
      detail::for_each_chunk_record(slots[slot], label, [&](const RecordView& inner) {
        if (inner.opcode != op(Opcode::kMessage)) return;
        ByteReader ir = detail::content_reader(inner, label);
        const auto m = detail::decode_message(ir);
        if (!accepts(filter, wanted, m.channel_id, m.log_time)) return;
        heap.push(Pending{m.log_time, ci.chunk_start_offset, inner.offset, slot, m});
        ++users;
      });
      slot_users[slot] = users;
      if (users == 0) free_slots.push_back(slot);
    };

    while (true) {
      while (next < chunks.size() &&
             (heap.empty() || chunks[next]->message_start_time <= heap.top().log_time))
        load(*chunks[next++]);
      if (heap.empty()) break;
      const Pending p = heap.top();
      heap.pop();
      const Channel& ch = channel_of(p.m.channel_id, p.chunk_offset);
      fn(MessageView{ch, schema_of(ch), p.m.sequence, p.m.log_time, p.m.publish_time, p.m.data});
      if (--slot_users[p.slot] == 0) free_slots.push_back(p.slot);
    }
  }

  void linear_messages(const MessageFilter& filter, const std::vector<bool>& wanted,
                       const std::function<void(const MessageView&)>& fn) const {
    std::vector<Message> all;
    Bytes records;
    auto take = [&](const detail::MessageRecordView& m) {
      if (!accepts(filter, wanted, m.channel_id, m.log_time)) return;
      all.push_back(
          Message{m.channel_id, m.sequence, m.log_time, m.publish_time, Bytes(m.data.begin(), m.data.end())});
    };
    detail::scan_records(file_, data_start_, footer_offset_, nullptr, [&](const RecordView& v) {
      ByteReader r = detail::content_reader(v, path());
      if (v.opcode == op(Opcode::kMessage)) take(detail::decode_message(r));
      if (v.opcode != op(Opcode::kChunk)) return;
      const auto c = detail::decode_chunk(r);
      detail::load_chunk(decompressor_, c, path(), v.offset, opt_.validate_crcs, opt_.max_chunk_uncompressed,
                         records);
      const std::string label = chunk_label(v.offset);
      detail::for_each_chunk_record(records, label, [&](const RecordView& inner) {
        if (inner.opcode != op(Opcode::kMessage)) return;
        ByteReader ir = detail::content_reader(inner, label);
        take(detail::decode_message(ir));
      });
    });
    std::stable_sort(all.begin(), all.end(),
                     [](const Message& a, const Message& b) { return a.log_time < b.log_time; });
    for (const auto& m : all) {
      const Channel& ch = channel_of(m.channel_id, 0);
      fn(MessageView{ch, schema_of(ch), m.sequence, m.log_time, m.publish_time, m.data});
    }
  }

  // Each entry of a MessageIndex must point at a Message on that channel with that log time.
  void check_message_index(const RecordView& v, std::uint64_t chunk_offset,
                           const Bytes& chunk_records) const {
    ByteReader r = detail::content_reader(v, path());
    const std::uint16_t channel = r.u16();
    const std::uint32_t n = r.u32();
    if (n % 16 != 0) fail(ErrorKind::kMalformed, v.offset, "message index array length not a multiple of 16");
    ByteReader entries(r.take(n, "message index entries"), path(), r.file_offset());
    const std::string label = chunk_label(chunk_offset);
    while (entries.remaining() > 0) {
      const std::uint64_t t = entries.u64();
      const std::uint64_t off = entries.u64();
      if (off >= chunk_records.size())
        fail(ErrorKind::kMalformed, v.offset,
             "message index offset past the chunk at " + std::to_string(chunk_offset));
      ByteReader cr(std::span<const std::uint8_t>(chunk_records).subspan(static_cast<std::size_t>(off)),
                    label, off);
      const RecordView m = detail::next_record(cr);
      ByteReader mr = detail::content_reader(m, label);
      if (m.opcode != op(Opcode::kMessage))
        fail(ErrorKind::kMalformed, v.offset, "message index points at a non-message");
      const auto msg = detail::decode_message(mr);
      if (msg.channel_id != channel || msg.log_time != t)
        fail(ErrorKind::kMalformed, v.offset, "message index entry disagrees with the message it points at");
    }
  }

  detail::InputFile file_;
  ReadOptions opt_;
  Header header_;
  Footer footer_;
  std::uint64_t footer_offset_ = 0;
  std::uint64_t data_start_ = 0;
  bool has_summary_ = false;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  std::vector<RecordRef> metadata_refs_;
  std::vector<RecordRef> attachment_refs_;
  // Reading is logically const; these only cache decompression contexts and buffers.
  mutable detail::ChunkDecompressor decompressor_;
  mutable Bytes scratch_;
};

Reader::Reader(const std::string& path, ReadOptions options) : impl_(std::make_unique<Impl>(path, options)) {}
Reader::~Reader() = default;
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;

const std::string& Reader::path() const {
  return impl_->path();
}
const Header& Reader::header() const {
  return impl_->header();
}
bool Reader::has_summary() const {
  return impl_->has_summary();
}
const std::map<std::uint16_t, Schema>& Reader::schemas() const {
  return impl_->schemas();
}
const std::map<std::uint16_t, Channel>& Reader::channels() const {
  return impl_->channels();
}
const Statistics& Reader::statistics() const {
  return impl_->statistics();
}
const std::vector<ChunkIndex>& Reader::chunk_indexes() const {
  return impl_->chunk_indexes();
}
std::vector<Metadata> Reader::metadata() const {
  return impl_->metadata();
}
std::vector<Attachment> Reader::attachments() const {
  return impl_->attachments();
}
void Reader::for_each_message(const MessageFilter& filter,
                              const std::function<void(const MessageView&)>& on_message) const {
  impl_->for_each_message(filter, on_message);
}
std::vector<Message> Reader::read_messages(const MessageFilter& filter) const {
  std::vector<Message> out;
  impl_->for_each_message(filter, [&](const MessageView& m) {
    out.push_back(
        Message{m.channel.id, m.sequence, m.log_time, m.publish_time, Bytes(m.data.begin(), m.data.end())});
  });
  return out;
}
void Reader::verify() const {
  impl_->verify();
}

}  // namespace vdt::mcap
