// What the format readers' tests share: 5x4x3 values of a type with its lowest and highest, and
// the check that a volume read back holds them in the frame the tests' writers give it.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "topology/input/volume.h"

namespace topovol::test {

constexpr int64_t kFormatX = 5, kFormatY = 4, kFormatZ = 3, kFormatCount = kFormatX * kFormatY * kFormatZ;
// The spacing and origin each writer puts in its file (NRRD's directions and origin, NIfTI's sform).
constexpr std::array<double, 3> kWrittenSpacing{0.5, 2, 0.25}, kWrittenOrigin{10, -20, 30.5};

// A ramp over the voxels with T's lowest and highest value at two of them.
template <class T> std::vector<T> extremeValues() {
  std::vector<T> v(kFormatCount);
  for (int64_t i = 0; i < kFormatCount; ++i) v[i] = T(i % 7 + 3 * (i / 7));
  v[1] = std::numeric_limits<T>::lowest();
  v[kFormatCount - 2] = std::numeric_limits<T>::max();
  return v;
}

template <class T> void checkReadBack(const Volume& v, const std::vector<T>& values, ScalarType expected) {
  CHECK(v.type == expected);
  CHECK(v.dims == Dims{kFormatX, kFormatY, kFormatZ});
  CHECK(v.spacing == kWrittenSpacing);
  CHECK(v.origin == kWrittenOrigin);
  REQUIRE(v.bytes.size() == values.size() * sizeof(T));
  CHECK(std::equal(values.begin(), values.end(), v.data<T>()));
}

}  // namespace topovol::test
