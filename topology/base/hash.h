// A counter-based random source: the same numbers on every machine and for every thread count,
// because each number is a hash of what it is for (a seed, a voxel, a pixel and pass), never the
// next draw of a shared generator.
#pragma once

#include <cstdint>

namespace topovol {

// splitmix64's finaliser (Steele, Lea and Flood 2014).
inline uint64_t mixBits(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// A uniform number in [0, 1) from the top 53 bits of a hash.
inline double unitInterval(uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

}  // namespace topovol
