// Radix sort of the vertices by value.
#include "topology/vertex_order.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <numeric>
#include <type_traits>

#include <tbb/parallel_for.h>

namespace topovol {

namespace {

// Maps a value to an unsigned integer with the same order.
template <class T> auto orderedKey(T value) {
  if constexpr (std::is_same_v<T, float> || std::is_same_v<T, double>) {
    using U = std::conditional_t<std::is_same_v<T, float>, uint32_t, uint64_t>;
    if (value == T(0)) value = T(0);  // -0.0 sorts with +0.0
    const U bits = std::bit_cast<U>(value);
    const U sign = U(1) << (sizeof(U) * 8 - 1);
    return (bits & sign) ? U(~bits) : U(bits | sign);
  } else {
    using U = std::make_unsigned_t<T>;
    return static_cast<U>(static_cast<U>(value) ^ (std::is_signed_v<T> ? U(1) << (sizeof(U) * 8 - 1) : U(0)));
  }
}

// Fixed chunking keeps the sort independent of the thread count.
constexpr int kChunks = 32;

// One stable counting-sort pass on the digit (key >> shift) & mask, from (keys, ids) to (outKeys, outIds).
template <class K> void radixPass(const LargeVector<K>& keys, const LargeVector<int32_t>& ids, LargeVector<K>& outKeys,
                                  LargeVector<int32_t>& outIds, int shift, int bits, bool& skipped) {
  const int64_t n = static_cast<int64_t>(keys.size());
  const std::size_t bins = std::size_t(1) << bits;
  const K mask = static_cast<K>(bins - 1);
  std::vector<int64_t> counts(kChunks * bins, 0);
  auto chunkBegin = [n](int c) { return n * c / kChunks; };
  tbb::parallel_for(0, kChunks, [&](int c) {
    int64_t* h = &counts[c * bins];
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i) ++h[(keys[i] >> shift) & mask];
  });
  // A digit that is the same for every key leaves the order as it is.
  for (std::size_t b = 0; b < bins; ++b) {
    int64_t total = 0;
    for (int c = 0; c < kChunks; ++c) total += counts[c * bins + b];
    if (total == n) {
      skipped = true;
      return;
    }
    if (total != 0) break;
  }
  skipped = false;
  int64_t offset = 0;
  for (std::size_t b = 0; b < bins; ++b) {
    for (int c = 0; c < kChunks; ++c) {
      const int64_t count = counts[c * bins + b];
      counts[c * bins + b] = offset;
      offset += count;
    }
  }
  tbb::parallel_for(0, kChunks, [&](int c) {
    int64_t* next = &counts[c * bins];
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i) {
      const int64_t to = next[(keys[i] >> shift) & mask]++;
      outKeys[to] = keys[i];
      outIds[to] = ids[i];
    }
  });
}

// 8- and 16-bit values: one stable counting sort of the ids, straight from the values.
template <class T> LargeVector<int32_t> countingSortedIds(const T* values, int64_t n) {
  using U = std::make_unsigned_t<T>;
  const std::size_t bins = std::size_t(1) << (sizeof(T) * 8);
  std::vector<int64_t> next(kChunks * bins, 0);
  auto chunkBegin = [n](int c) { return n * c / kChunks; };
  tbb::parallel_for(0, kChunks, [&](int c) {
    int64_t* h = &next[c * bins];
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i) ++h[static_cast<U>(orderedKey(values[i]))];
  });
  int64_t offset = 0;
  for (std::size_t b = 0; b < bins; ++b)
    for (int c = 0; c < kChunks; ++c) {
      const int64_t count = next[c * bins + b];
      next[c * bins + b] = offset;
      offset += count;
    }
  LargeVector<int32_t> ids(n);
  tbb::parallel_for(0, kChunks, [&](int c) {
    int64_t* h = &next[c * bins];
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i)
      ids[h[static_cast<U>(orderedKey(values[i]))]++] = static_cast<int32_t>(i);
  });
  return ids;
}

template <class T> LargeVector<int32_t> sortedIds(const T* values, int64_t n) {
  if constexpr (sizeof(T) <= 2) {
    return countingSortedIds(values, n);
  } else {
    using K = decltype(orderedKey(T{}));
    LargeVector<K> keys(n), tmpKeys(n);
    LargeVector<int32_t> ids(n), tmpIds(n);
    tbb::parallel_for(int64_t(0), n, [&](int64_t i) {
      keys[i] = orderedKey(values[i]);
      ids[i] = static_cast<int32_t>(i);
    });
    constexpr int keyBits = static_cast<int>(sizeof(K) * 8), digitBits = 11;
    for (int shift = 0; shift < keyBits; shift += digitBits) {
      bool skipped = false;
      radixPass(keys, ids, tmpKeys, tmpIds, shift, std::min(digitBits, keyBits - shift), skipped);
      if (!skipped) {
        keys.swap(tmpKeys);
        ids.swap(tmpIds);
      }
    }
    return ids;
  }
}

}  // namespace

std::vector<std::pair<int32_t, int32_t>> selectInOrder(const LargeVector<uint8_t>& selected, const VertexOrder& vo) {
  const int64_t n = static_cast<int64_t>(vo.order.size());
  auto chunkBegin = [n](int c) { return n * c / kChunks; };
  std::vector<int64_t> before(kChunks + 1, 0);
  tbb::parallel_for(0, kChunks, [&](int c) {
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i) before[c + 1] += selected[vo.order[i]];
  });
  std::partial_sum(before.begin(), before.end(), before.begin());
  std::vector<std::pair<int32_t, int32_t>> out(before.back());
  tbb::parallel_for(0, kChunks, [&](int c) {
    int64_t k = before[c];
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i)
      if (const int32_t v = vo.order[i]; selected[v]) out[k++] = {static_cast<int32_t>(i), v};
  });
  return out;
}

VertexOrder sortVertices(const Volume& volume) {
  VertexOrder result;
  const int64_t n = volume.voxelCount();
  result.order = visitValues(volume, [n](const auto* values) { return sortedIds(values, n); });
  return result;
}

}  // namespace topovol
