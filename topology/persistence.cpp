// Persistence curve from pairs.
#include "topology/persistence.h"

#include <algorithm>
#include <tuple>

namespace topovol {

void sortPairs(std::vector<PersistencePair>& pairs) {
  std::sort(pairs.begin(), pairs.end(), [](const PersistencePair& a, const PersistencePair& b) {
    return std::tie(a.type, a.birthVertex, a.deathVertex) < std::tie(b.type, b.birthVertex, b.deathVertex);
  });
}

std::vector<CurvePoint> persistenceCurve(const std::vector<PersistencePair>& pairs) {
  std::vector<double> p;
  p.reserve(pairs.size());
  for (const auto& pair : pairs) p.push_back(pair.persistence());
  std::sort(p.begin(), p.end());
  std::vector<CurvePoint> curve;
  const int64_t total = static_cast<int64_t>(p.size());
  for (int64_t i = 0; i < total; ++i) {
    if (i > 0 && p[i] == p[i - 1]) continue;
    curve.push_back({p[i], total - i});
  }
  return curve;
}

}  // namespace topovol
