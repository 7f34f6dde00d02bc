#pragma once

// Which message ids an endpoint is sent: all, only an allow-list, or all but a block-list. The ids are a
// sorted vector filled at configuration time; the hot path does a binary search and never allocates.

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace vdt::mavlink_router {

class MsgIdFilter {
 public:
  enum class Kind : std::uint8_t { pass_all, allow, block };

  MsgIdFilter() = default;
  static MsgIdFilter allow(std::vector<std::uint32_t> ids) {
    return MsgIdFilter(Kind::allow, std::move(ids));
  }
  static MsgIdFilter block(std::vector<std::uint32_t> ids) {
    return MsgIdFilter(Kind::block, std::move(ids));
  }

  [[nodiscard]] bool passes(std::uint32_t msgid) const noexcept {
    if (kind_ == Kind::pass_all) {
      return true;
    }
    const bool listed = std::binary_search(ids_.begin(), ids_.end(), msgid);
    return kind_ == Kind::allow ? listed : !listed;
  }
  [[nodiscard]] Kind kind() const noexcept { return kind_; }
  [[nodiscard]] const std::vector<std::uint32_t>& ids() const noexcept { return ids_; }

 private:
  MsgIdFilter(Kind kind, std::vector<std::uint32_t> ids) : kind_(kind), ids_(std::move(ids)) {
    std::sort(ids_.begin(), ids_.end());
    ids_.erase(std::unique(ids_.begin(), ids_.end()), ids_.end());
  }

  Kind kind_ = Kind::pass_all;
  std::vector<std::uint32_t> ids_;
};

}  // namespace vdt::mavlink_router
