// Execution-time (or latency) statistics with fixed memory: a histogram of 1 us bins up to a ceiling plus an
// overflow bin, the exact maximum and minimum, the count and the sum. record() is O(1), allocation-free and
// lock-free (one writer); percentiles are read off the bins (the bin's upper edge: a conservative estimate,
// never an underestimate by more than zero and never an overestimate by more than one bin).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

namespace rmpwbc::hal::rt {

template <int kBins = 10000, std::int64_t kBinWidthNs = 1000>
class ExecutionHistogram {
  static_assert(kBins > 0 && kBinWidthNs > 0, "histogram needs bins of positive width");

 public:
  void record(std::int64_t duration_ns) {
    const std::int64_t d = duration_ns < 0 ? 0 : duration_ns;
    const std::int64_t bin = d / kBinWidthNs;
    if (bin >= kBins) {
      ++overflow_;
    } else {
      ++bins_[static_cast<std::size_t>(bin)];
    }
    ++count_;
    sum_ns_ += d;
    max_ns_ = std::max(max_ns_, d);
    min_ns_ = std::min(min_ns_, d);
  }

  void reset() { *this = ExecutionHistogram{}; }

  // The q-quantile (q in [0, 1]) as the upper edge of the bin holding it; the exact maximum when it falls in
  // the overflow bin or q == 1. Zero without samples.
  [[nodiscard]] std::int64_t percentileNs(double q) const {
    if (count_ == 0) return 0;
    if (q >= 1.0) return max_ns_;
    const double clamped = q < 0.0 ? 0.0 : q;
    // The smallest rank r (1-based) with r >= q * count.
    auto rank = static_cast<std::uint64_t>(clamped * static_cast<double>(count_));
    if (static_cast<double>(rank) < clamped * static_cast<double>(count_)) ++rank;
    rank = std::max<std::uint64_t>(rank, 1);
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      seen += bins_[b];
      if (seen >= rank) return std::min(static_cast<std::int64_t>(b + 1) * kBinWidthNs, max_ns_);
    }
    return max_ns_;
  }

  [[nodiscard]] std::int64_t p50Ns() const { return percentileNs(0.50); }
  [[nodiscard]] std::int64_t p99Ns() const { return percentileNs(0.99); }
  [[nodiscard]] std::int64_t maxNs() const { return count_ == 0 ? 0 : max_ns_; }
  [[nodiscard]] std::int64_t minNs() const { return count_ == 0 ? 0 : min_ns_; }
  [[nodiscard]] double meanNs() const {
    return count_ == 0 ? 0.0 : static_cast<double>(sum_ns_) / static_cast<double>(count_);
  }
  [[nodiscard]] std::uint64_t count() const { return count_; }
  [[nodiscard]] std::uint64_t overflow() const { return overflow_; }
  static constexpr std::int64_t ceilingNs() { return kBins * kBinWidthNs; }

 private:
  std::array<std::uint32_t, static_cast<std::size_t>(kBins)> bins_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  std::int64_t sum_ns_ = 0;
  std::int64_t max_ns_ = 0;
  std::int64_t min_ns_ = std::numeric_limits<std::int64_t>::max();
};

}  // namespace rmpwbc::hal::rt
