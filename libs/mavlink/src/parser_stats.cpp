#include <string>

#include "vdt/mavlink/parser.hpp"

namespace vdt::mavlink {

std::string to_string(const ParserStats& s) {
  const std::pair<const char*, std::uint64_t> counters[] = {
      {"bytes_in", s.bytes_in},
      {"bytes_delivered", s.bytes_delivered},
      {"bytes_discarded", s.bytes_discarded},
      {"frames", s.frames},
      {"frames_v1", s.frames_v1},
      {"frames_signed", s.frames_signed},
      {"unknown_id", s.unknown_id},
      {"bad_crc", s.bad_crc},
      {"bad_signature", s.bad_signature},
      {"replay", s.replay},
      {"stale_stream", s.stale_stream},
      {"stream_table_full", s.stream_table_full},
      {"unsigned_rejected", s.unsigned_rejected},
      {"truncated", s.truncated},
      {"bad_incompat_flags", s.bad_incompat_flags},
      {"bad_length", s.bad_length},
      {"invalid_source", s.invalid_source},
      {"v1_rejected", s.v1_rejected},
  };
  std::string out;
  for (const auto& [name, value] : counters) {
    if (value != 0) {
      if (!out.empty()) {
        out += ' ';
      }
      out += name;
      out += '=';
      out += std::to_string(value);
    }
  }
  return out.empty() ? "nothing" : out;
}

}  // namespace vdt::mavlink
