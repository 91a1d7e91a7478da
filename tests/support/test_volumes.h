// Small volumes built in code for the topology tests, and a path to the shared data.
#pragma once

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "topology/input/volume.h"

namespace topovol::test {

// A float32 volume with f(x, y, z) at each voxel.
inline Volume floatVolume(const Dims& dims, const std::function<double(int, int, int)>& f) {
  Volume v = makeVolume(dims, ScalarType::Float32, "test volume");
  float* out = v.data<float>();
  int64_t i = 0;
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) out[i++] = static_cast<float>(f(x, y, z));
  return v;
}

// A uint8 volume of random values in [0, levels): few levels tie everywhere.
inline Volume randomBytes(const Dims& dims, int levels, unsigned seed) {
  Volume v = makeVolume(dims, ScalarType::UInt8, "random " + std::to_string(levels) + " levels");
  std::mt19937 random(seed);
  uint8_t* out = v.data<uint8_t>();
  for (int64_t i = 0; i < v.voxelCount(); ++i) out[i] = uint8_t(random() % levels);
  return v;
}

// A file of the shared data folder (TOPOVOL_SHARED_DIR, set by CMake).
inline std::string sharedData(const std::string& file) { return std::string(TOPOVOL_SHARED_DIR) + "/data/" + file; }

inline double gaussian(double x, double y, double z, double cx, double cy, double cz, double s) {
  const double d2 = (x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz);
  return std::exp(-d2 / (2 * s * s));
}

}  // namespace topovol::test
