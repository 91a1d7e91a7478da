// Synthetic volumes for tests, benchmarks and the README's default job.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "topology/input/volume.h"

namespace topovol {

struct GenerateRecipe {
  std::string name = "phantom";  // "gaussians", "phantom" or "noise"
  Dims dims{64, 64, 64};
  ScalarType type = ScalarType::UInt8;
  uint64_t seed = 1;
  int count = 8;       // gaussians: how many
  double noise = 0.0;  // amplitude of uniform noise, as a fraction of the value range
  int levels = 4;      // noise: number of distinct values (many ties)
};

// Most bumps a gaussians volume may have: each costs a pass over the voxels near it.
inline constexpr int kMaxBumps = 100000;

// The recipe names generateVolume knows.
const std::vector<std::string>& recipeNames();

// gaussians: a sum of `count` Gaussian bumps of random centre, width and height (seeded), plus noise.
// phantom: the Tooth problem in miniature: a bright shell around an inner cavity whose values
//   match the background outside, a denser cap on one side, smooth edges and noise.
// noise: independent uniform values from `levels` levels (a stress test for ties).
// Integer types span [0, largest value] (or the type's range for signed types' positive half);
// float types span [0, 1]. The same recipe gives the same bytes on every machine.
// Throws InputError for an unknown name or bad dimensions.
Volume generateVolume(const GenerateRecipe& recipe, const WorkAfterLoad& work = {});

}  // namespace topovol
