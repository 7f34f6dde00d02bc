#include "vdt/twin/lateness.hpp"

#include <algorithm>
#include <cmath>

namespace vdt::twin {

void LatenessHistogram::add(std::int64_t late_ns) {
  // Early (a wake before the deadline cannot happen with absolute sleeps, but clocks are read twice) counts as on time.
  const std::int64_t ns = std::max<std::int64_t>(late_ns, 0);
  const auto bin = std::min<std::size_t>(static_cast<std::size_t>(ns / kBinNs), kBins - 1);
  ++bins_[bin];
  ++count_;
  max_ns_ = std::max(max_ns_, ns);
}

void LatenessHistogram::merge(const LatenessHistogram& other) {
  for (std::size_t i = 0; i < kBins; ++i) bins_[i] += other.bins_[i];
  count_ += other.count_;
  max_ns_ = std::max(max_ns_, other.max_ns_);
}

std::int64_t LatenessHistogram::quantile_ns(double p) const {
  if (count_ == 0) return 0;
  const auto rank = static_cast<std::uint64_t>(std::ceil(std::clamp(p, 0.0, 1.0) * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kBins; ++i) {
    seen += bins_[i];
    if (seen >= std::max<std::uint64_t>(rank, 1)) return i + 1 == kBins ? max_ns_ : static_cast<std::int64_t>(i + 1) * kBinNs;
  }
  return max_ns_;
}

}  // namespace vdt::twin
