// The vertex order is (value, id) for every value type, checked against std::sort.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>

#include "topology/input/generate.h"
#include "topology/vertex_order.h"

using namespace topovol;

namespace {

template <class T> void checkAgainstStdSort(const std::vector<T>& values) {
  Volume v = makeVolume({static_cast<int64_t>(values.size()), 1, 1}, scalarTypeOf<T>(), "t");
  std::memcpy(v.bytes.data(), values.data(), v.bytes.size());
  const VertexOrder vo = sortVertices(v);
  std::vector<int32_t> expected(values.size());
  std::iota(expected.begin(), expected.end(), 0);
  std::stable_sort(expected.begin(), expected.end(), [&](int32_t a, int32_t b) { return values[a] < values[b]; });
  REQUIRE(std::equal(expected.begin(), expected.end(), vo.order.begin()));
  for (std::size_t i = 1; i < values.size(); ++i)
    REQUIRE(precedes(vo.order[i - 1], values[vo.order[i - 1]], vo.order[i], values[vo.order[i]]));
}

template <class T> std::vector<T> randomValues(int n, T lo, T hi, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<T> v(n);
  for (auto& x : v) {
    if constexpr (std::is_floating_point_v<T>)
      x = std::uniform_real_distribution<T>(lo, hi)(rng);
    else
      x = static_cast<T>(std::uniform_int_distribution<int64_t>(lo, hi)(rng));
  }
  return v;
}

}  // namespace

TEST_CASE("integer types sort by value then id", "[topology]") {
  checkAgainstStdSort(randomValues<uint8_t>(5000, 0, 255, 1));
  checkAgainstStdSort(randomValues<int8_t>(5000, -128, 127, 2));
  checkAgainstStdSort(randomValues<uint16_t>(5000, 0, 65535, 3));
  checkAgainstStdSort(randomValues<int16_t>(5000, -32768, 32767, 4));
  checkAgainstStdSort(randomValues<uint32_t>(5000, 0, std::numeric_limits<uint32_t>::max(), 5));
  checkAgainstStdSort(
      randomValues<int32_t>(5000, std::numeric_limits<int32_t>::min(), std::numeric_limits<int32_t>::max(), 6));
  checkAgainstStdSort(randomValues<int32_t>(5000, -3, 3, 7));  // many ties
}

TEST_CASE("floats sort with negatives, signed zeros and extremes", "[topology]") {
  auto f = randomValues<float>(3000, -1e3f, 1e3f, 8);
  const float big = std::numeric_limits<float>::max(), tiny = std::numeric_limits<float>::denorm_min();
  f.insert(f.end(), {-0.0f, 0.0f, -0.0f, big, -big, tiny, -tiny, 0.0f, big, -big});
  checkAgainstStdSort(f);
  auto d = randomValues<double>(3000, -1e300, 1e300, 9);
  d.insert(d.end(), {-0.0, 0.0, std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 1e-310});
  checkAgainstStdSort(d);
}

TEST_CASE("a constant volume keeps id order", "[topology]") {
  checkAgainstStdSort(std::vector<uint16_t>(777, 42));
  checkAgainstStdSort(std::vector<float>(1, 1.5f));
}

TEST_CASE("keys whose low digits are all equal sort too", "[topology]") {
  // Small whole numbers as floats and doubles: their low 16 (and 11) bits are zero, so a pass's
  // digit is the same for every key.
  std::vector<float> f;
  std::vector<double> d;
  for (int x : randomValues<int32_t>(4000, -8, 8, 10)) {
    f.push_back(float(x));
    d.push_back(double(x));
  }
  checkAgainstStdSort(f);
  checkAgainstStdSort(d);
}
