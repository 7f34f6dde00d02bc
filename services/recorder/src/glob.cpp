#include "vdt/recorder/glob.hpp"

namespace vdt::recorder {
namespace {

// Length of the set starting at pattern[i] == '[' (through its ']'), or 0 if it never closes.
size_t set_length(std::string_view p, size_t i) {
  size_t j = i + 1;
  if (j < p.size() && p[j] == '!') ++j;
  if (j < p.size() && p[j] == ']') ++j;  // a leading ']' is a member, as in fnmatch
  while (j < p.size() && p[j] != ']') ++j;
  return j < p.size() ? j - i + 1 : 0;
}

bool set_contains(std::string_view set, char c) {
  // set is "[...]"
  size_t i = 1;
  bool negate = false;
  if (set[i] == '!') {
    negate = true;
    ++i;
  }
  bool found = false;
  for (size_t end = set.size() - 1; i < end; ++i) {
    if (i + 2 < end && set[i + 1] == '-') {
      if (c >= set[i] && c <= set[i + 2]) found = true;
      i += 2;
    } else if (set[i] == c) {
      found = true;
    }
  }
  return found != negate;
}

bool match_from(std::string_view p, size_t pi, std::string_view t, size_t ti) {
  while (pi < p.size()) {
    const char c = p[pi];
    if (c == '*') {
      while (pi < p.size() && p[pi] == '*') ++pi;
      if (pi == p.size()) return true;
      for (size_t k = ti; k <= t.size(); ++k)
        if (match_from(p, pi, t, k)) return true;
      return false;
    }
    if (ti >= t.size()) return false;
    if (c == '?') {
      ++pi;
      ++ti;
    } else if (c == '[') {
      const size_t n = set_length(p, pi);
      if (!set_contains(p.substr(pi, n), t[ti])) return false;
      pi += n;
      ++ti;
    } else {
      if (c != t[ti]) return false;
      ++pi;
      ++ti;
    }
  }
  return ti == t.size();
}

}  // namespace

void check_pattern(std::string_view pattern) {
  const std::string p(pattern);
  if (pattern.empty()) throw PatternError(p, "empty pattern");
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '[') {
      const size_t n = set_length(pattern, i);
      if (n == 0) throw PatternError(p, "'[' at position " + std::to_string(i) + " is never closed by ']'");
      const size_t members = n - 2 - (pattern[i + 1] == '!' ? 1 : 0);
      if (members == 0) throw PatternError(p, "empty character set at position " + std::to_string(i));
      i += n - 1;
    } else if (pattern[i] == ']') {
      throw PatternError(p, "']' at position " + std::to_string(i) + " without an opening '['");
    } else if (static_cast<unsigned char>(pattern[i]) < 0x20) {
      throw PatternError(p, "control character at position " + std::to_string(i));
    }
  }
}

bool glob_match(std::string_view pattern, std::string_view text) {
  check_pattern(pattern);
  return match_from(pattern, 0, text, 0);
}

bool TopicSelection::selects(std::string_view topic) const {
  bool in = false;
  for (const auto& p : include) in = in || glob_match(p, topic);
  if (!in) return false;
  for (const auto& p : exclude)
    if (glob_match(p, topic)) return false;
  return true;
}

}  // namespace vdt::recorder
