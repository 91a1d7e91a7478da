// Light transport through the segments (render.mode "path"): one path per pixel and pass, with
// free flights by delta tracking and shadow rays by ratio tracking against the majorants of 4^3
// voxel regions along a walk over their grid, so hidden and transparent space draws no collision. At each
// collision the medium emits (TransferFunction::emission), the sun is sampled in its cone (next
// event), and the path scatters by Henyey-Greenstein with the colour as albedo; after
// PathSettings::maxBounces scatterings the sky is gathered along one more phase-sampled direction.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "render/environment_map.h"
#include "render/medium.h"
#include "render/ray_marcher.h"
#include "render/scene/scene.h"
#include "topology/base/base.h"

namespace topovol {

struct PathLights {
  std::array<float, 3> sun{0, 0, 0};  // irradiance, linear
  Vec3 towardsSun{0, 0, 1};           // unit, world
  double cosSunRadius = 1;            // of the sun's angular radius
  std::array<float, 3> skyTop{0, 0, 0}, skyBottom{0, 0, 0};
  const EnvironmentMap* skyMap = nullptr;  // instead of the gradient; not owned
  float skyStrength = 1;
  double cosSkyTurn = 1, sinSkyTurn = 0;   // the rotation about +z applied before a map's lookup
  bool skyVisible = false;                   // eye rays that leave see the sky, else the background
  std::array<float, 3> background{0, 0, 0};  // linear
};

// What a path reads; it owns nothing but the medium's per-table parameters.
struct PathScene {
  Medium medium;
  Vec3 origin{0, 0, 0}, spacing{1, 1, 1};  // index to world
  int maxBounces = 4;
  PathLights lights;
};

// Per-thread counts.
struct PathScratch {
  int64_t collisions = 0;  // tentative collisions (real and null), summed over paths
  int64_t capped = 0;      // paths stopped at kMostCollisions
};

// A path past this many tentative collisions (an extreme density scale against a loose majorant)
// stops and adds nothing more; PathScratch::capped counts them.
constexpr int64_t kMostCollisions = int64_t{1} << 20;

// The radiance (linear RGB) one path from `eye` along unit `dir` (world) brings back, and 1 if its
// first flight met the medium (else 0: the mean over passes is the eye ray's opacity): the sample
// of pixel `pixel` in pass `pass` (from 1), whose random numbers are a hash of both.
std::array<float, 4> tracePath(const PathScene& scene, const Vec3& eye, const Vec3& dir, uint64_t pixel, int pass,
                               PathScratch& scratch);

// The medium over what the marcher reads (`march`: the pool, the boundary rule, the leaves'
// tables), with tables for `functions` (by table index, as march.tables) over the values
// [lo, hi] made into `tables`, which it points at; extinction per world unit = perWorldUnit times
// extinctionPerVoxel. Majorants: mediumBounds, scaled so. Its cost is a pass over the leaves, so
// the renderer remakes it only when the transfer functions, segments or density change.
Medium pathMedium(const MarchScene& march, const std::vector<const TransferFunction*>& functions, double lo,
                  double hi, double perWorldUnit, std::vector<TransferTable>& tables);

// The path scene of `settings` (bounces, sun, sky, background) over `medium`, with `skyMap`
// (settings.path.skyMap read, or null for the gradient sky).
PathScene pathScene(const MarchScene& march, const Medium& medium, const RenderSettings& settings,
                    const EnvironmentMap* skyMap);

}  // namespace topovol
