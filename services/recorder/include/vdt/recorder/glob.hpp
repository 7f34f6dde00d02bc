// Topic selection by shell-style patterns: '*' any run of characters (slashes included), '?' one character,
// '[abc]', '[a-z]', '[!abc]' one character of (not of) a set.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace vdt::recorder {

class PatternError : public std::invalid_argument {
 public:
  PatternError(const std::string& pattern, const std::string& reason)
      : std::invalid_argument("pattern '" + pattern + "': " + reason), reason_(reason) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

// Throws PatternError if the pattern is empty or has an unterminated or empty '[...]' set.
void check_pattern(std::string_view pattern);
// True if text matches the whole pattern (checked with check_pattern first).
bool glob_match(std::string_view pattern, std::string_view text);

// A topic is selected if it matches one include pattern and no exclude pattern.
struct TopicSelection {
  std::vector<std::string> include{"*"};
  std::vector<std::string> exclude;
  bool selects(std::string_view topic) const;
};

}  // namespace vdt::recorder
