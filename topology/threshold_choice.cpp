// Thresholds from the pruning keys: candidate j prunes the j smallest distinct keys.
#include "topology/threshold_choice.h"

#include <algorithm>
#include <cmath>

#include "topology/topology.h"

namespace topovol {

namespace {

// The candidate thresholds: below every key, then in the middle of each gap between successive
// distinct keys, then above the largest; keys floored at `floor` (> 0).
class Candidates {
 public:
  Candidates(const Topology& t, double floor) : topology_(t), floor_(floor) {
    for (const PruningEvent& e : t.pruning.events) keys_.push_back(std::max(e.key, floor));
    keys_.erase(std::unique(keys_.begin(), keys_.end()), keys_.end());  // keys never decrease
  }
  size_t size() const { return keys_.size() + 1; }
  // Bounds of candidate j's gap: (lower, upper]; the last one's upper bound is twice its lower.
  double lower(size_t j) const { return j == 0 ? floor_ / 2 : keys_[j - 1]; }
  double upper(size_t j) const { return j < keys_.size() ? keys_[j] : 2 * lower(j); }
  double threshold(size_t j) const {
    const double t = std::sqrt(lower(j)) * std::sqrt(upper(j));  // no overflow near DBL_MAX
    return std::clamp(t, std::nextafter(lower(j), upper(j)), upper(j));
  }
  double gap(size_t j) const { return std::log(upper(j)) - std::log(lower(j)); }
  size_t count(size_t j) const { return segmentCountAt(topology_, threshold(j)); }
  // The first candidate leaving at most n segments (counts never grow with j).
  size_t firstAtMost(size_t n) const {
    size_t lo = 0, hi = size() - 1;
    while (lo < hi) {
      const size_t mid = lo + (hi - lo) / 2;
      count(mid) <= n ? hi = mid : lo = mid + 1;
    }
    return lo;
  }

 private:
  const Topology& topology_;
  double floor_;
  std::vector<double> keys_;
};

double floorOf(const Topology& t) {
  const double span = t.valueRange[1] / 2 - t.valueRange[0] / 2;  // halves: ±DBL_MAX ranges
  return span > 0 ? std::max(span * 2e-3, std::numeric_limits<double>::min()) : 1.0;
}

}  // namespace

size_t segmentCountAt(const Topology& topology, double threshold) {
  return size_t(segmentCount(topology.pruning, threshold));
}

double suggestedThreshold(const Topology& topology) {
  const Candidates c(topology, floorOf(topology));
  size_t best = c.firstAtMost(kSuggestedMaxSegments);
  for (size_t j = best + 1; j < c.size() && c.count(j) >= 2; ++j)
    if (c.gap(j) > c.gap(best)) best = j;
  return c.threshold(best);
}

double thresholdForSegmentCount(const Topology& topology, size_t count) {
  const Candidates c(topology, floorOf(topology));
  const size_t j = c.firstAtMost(count);
  if (j > 0 && c.count(j - 1) - count <= count - c.count(j)) return c.threshold(j - 1);
  return c.threshold(j);
}

}  // namespace topovol
