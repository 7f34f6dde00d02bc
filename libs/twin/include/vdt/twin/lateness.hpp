// How late things happened against their deadlines, as a histogram: cheap enough to fill on every state round
// of every worker (one increment), exact to 10 microseconds up to 100 ms, and mergeable across workers.
#pragma once

#include <array>
#include <cstdint>

namespace vdt::twin {

class LatenessHistogram {
 public:
  static constexpr std::int64_t kBinNs = 10'000;
  static constexpr std::size_t kBins = 10'000;  // 0..100 ms; later samples go to the last bin and to max

  void add(std::int64_t late_ns);
  void merge(const LatenessHistogram& other);
  std::uint64_t count() const noexcept { return count_; }
  // The p-quantile (0..1) in nanoseconds, to the upper edge of its bin; 0 when empty.
  std::int64_t quantile_ns(double p) const;
  std::int64_t max_ns() const noexcept { return max_ns_; }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace vdt::twin
