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

// The most chunks of a parallel pass; the results are the same for any chunking and thread count.
constexpr int kChunks = 32;

// One stable counting sort of the positions [0, n) by digit(i) < 2^bits: place(to, i) moves
// position i to `to`, chunk by chunk in parallel. With skipUniform, a digit the same for every
// position leaves the order as it is: nothing is placed and the result is true.
template <class Digit, class Place>
bool countingPass(int64_t n, int bits, Digit&& digit, Place&& place, bool skipUniform = false) {
  const std::size_t bins = std::size_t(1) << bits;
  // At least as many positions a chunk as bins: a small volume needs no 16 MB of counts.
  const int chunks = int(std::clamp<int64_t>(n >> bits, 1, kChunks));
  std::vector<int64_t> next(chunks * bins, 0);
  auto chunkBegin = [n, chunks](int c) { return n * c / chunks; };
  tbb::parallel_for(0, chunks, [&](int c) {
    int64_t* h = &next[c * bins];
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i) ++h[digit(i)];
  });
  int64_t offset = 0;
  for (std::size_t b = 0; b < bins; ++b) {
    if (skipUniform && offset == 0) {
      int64_t total = 0;
      for (int c = 0; c < chunks; ++c) total += next[c * bins + b];
      if (total == n) return true;
    }
    for (int c = 0; c < chunks; ++c) {
      const int64_t count = next[c * bins + b];
      next[c * bins + b] = offset;
      offset += count;
    }
  }
  tbb::parallel_for(0, chunks, [&](int c) {
    int64_t* h = &next[c * bins];
    for (int64_t i = chunkBegin(c); i < chunkBegin(c + 1); ++i) place(h[digit(i)]++, i);
  });
  return false;
}

// 8- and 16-bit values: one stable counting sort of the ids, straight from the values.
template <class T> LargeVector<int32_t> countingSortedIds(const T* values, int64_t n) {
  using U = std::make_unsigned_t<T>;
  LargeVector<int32_t> ids(n);
  countingPass(
      n, sizeof(T) * 8, [&](int64_t i) { return static_cast<U>(orderedKey(values[i])); },
      [&](int64_t to, int64_t i) { ids[to] = static_cast<int32_t>(i); });
  return ids;
}

// 32-bit values: two passes of 16-bit digits. The first reads the keys from the values and keeps
// only each id's high digit beside it, so the sort holds 10 bytes a vertex at most, not the 16 of
// keys and ids sorted into a second pair of arrays.
template <class T> LargeVector<int32_t> twoPassSortedIds(const T* values, int64_t n) {
  LargeVector<int32_t> lowIds(n);
  LargeVector<uint16_t> high(n);
  countingPass(
      n, 16, [&](int64_t i) { return orderedKey(values[i]) & 0xffffu; },
      [&](int64_t to, int64_t i) {
        lowIds[to] = static_cast<int32_t>(i);
        high[to] = static_cast<uint16_t>(orderedKey(values[i]) >> 16);
      });
  LargeVector<int32_t> ids(n);
  countingPass(
      n, 16, [&](int64_t i) { return high[i]; }, [&](int64_t to, int64_t i) { ids[to] = lowIds[i]; });
  return ids;
}

// 64-bit values: passes of 11-bit digits over (key, id) pairs; a digit the same for every key is
// skipped.
template <class T> LargeVector<int32_t> pairSortedIds(const T* values, int64_t n) {
  using K = decltype(orderedKey(T{}));
  LargeVector<K> keys(n), tmpKeys(n);
  LargeVector<int32_t> ids(n), tmpIds(n);
  tbb::parallel_for(int64_t(0), n, [&](int64_t i) {
    keys[i] = orderedKey(values[i]);
    ids[i] = static_cast<int32_t>(i);
  });
  constexpr int keyBits = static_cast<int>(sizeof(K) * 8), digitBits = 11;
  for (int shift = 0; shift < keyBits; shift += digitBits) {
    const K mask = static_cast<K>((K(1) << std::min(digitBits, keyBits - shift)) - 1);
    const bool skipped = countingPass(
        n, std::min(digitBits, keyBits - shift), [&](int64_t i) { return (keys[i] >> shift) & mask; },
        [&](int64_t to, int64_t i) {
          tmpKeys[to] = keys[i];
          tmpIds[to] = ids[i];
        },
        true);
    if (!skipped) {
      keys.swap(tmpKeys);
      ids.swap(tmpIds);
    }
  }
  return ids;
}

template <class T> LargeVector<int32_t> sortedIds(const T* values, int64_t n) {
  if constexpr (sizeof(T) <= 2)
    return countingSortedIds(values, n);
  else if constexpr (sizeof(T) == 4)
    return twoPassSortedIds(values, n);
  else
    return pairSortedIds(values, n);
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

std::vector<std::pair<int32_t, int32_t>> nodesInOrder(
    std::initializer_list<const std::vector<std::array<int32_t, 2>>*> arcLists, const VertexOrder& order) {
  LargeVector<uint8_t> isNode(order.order.size(), 0);
  for (const auto* arcs : arcLists)
    for (const auto& [lo, hi] : *arcs) isNode[lo] = isNode[hi] = 1;
  return selectInOrder(isNode, order);
}

VertexOrder sortVertices(const Volume& volume) {
  VertexOrder result;
  const int64_t n = volume.voxelCount();
  result.order = visitValues(volume, [n](const auto* values) { return sortedIds(values, n); });
  return result;
}

}  // namespace topovol
