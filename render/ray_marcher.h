// One ray through the bricks: emission-absorption compositing, front to back, of samples taken
// every `step` along the ray at fixed positions (k + offset) * step, so that which bricks are
// crossed never shifts where samples fall.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "render/brick_bvh.h"
#include "render/grids/segment_volume.h"
#include "render/lighting.h"
#include "render/scene/scene.h"
#include "render/segment_rule.h"
#include "render/transfer_table.h"
#include "topology/topology.h"

namespace topovol {

struct MarchSettings {
  double step = 1;             // world units
  float stepVoxels = 1;        // the same in voxels: the opacity correction's step ratio
  float termination = 0.99f;   // stop once the ray's opacity reaches it
  bool shading = false;        // Blinn-Phong from central-difference gradients
  bool skipping = true;        // only inside the bricks Embree finds; else every leaf on the ray
  bool preintegrated = false;  // steps by TransferTable::integrate (tables made with integrals); else point samples
  Vec3 towardsLight{1, 1, 1};  // unit
  float ambient = 0.3f, diffuse = 0.7f, specular = 0.2f;
  SpecularPower shininess{32};
  std::array<float, 3> background{0, 0, 0};  // linear
};

// What the marcher reads; it owns nothing.
struct MarchScene {
  const BrickPool* pool = nullptr;
  const BrickBvh* bvh = nullptr;
  const std::vector<TransferTable>* tables = nullptr;
  const std::vector<uint32_t>* tableOfSegment = nullptr;  // segment id -> index into tables, or kNoTable
  // Per leaf, the table all its voxels take (kNoTable: none is shown), or kMixedLeaf: then
  // the segment rule decides sample by sample.
  const std::vector<uint32_t>* tableOfLeaf = nullptr;
  // Exact boundaries (pool->cornerLabels filled); null: the nearest voxel's segment.
  const SegmentHierarchy* hierarchy = nullptr;
  const std::vector<uint64_t>* uniformCorners = nullptr;  // with it: uniformCornerCells
  // VisibleSpace::voxelCellBits (widened for pre-integrated steps); null: march every sample.
  const std::vector<uint64_t>* visibleCells = nullptr;
  Vec3 origin{0, 0, 0}, spacing{1, 1, 1};                 // index to world
  MarchSettings settings;
};

// Per-thread buffers, reused from ray to ray.
struct MarchScratch {
  std::array<RayHits, kPacketSize> hits;
  std::vector<std::array<double, 2>> spans;
  int64_t samples = 0;  // samples taken inside a shown segment, summed over rays
  int64_t leaves = 0;   // leaves with visible bricks crossed, summed over rays
  // Of the last chunk whose bricks were collected, the share of the rays' length inside them; the
  // chunks marched whole since, and how many to march whole before collecting again (marchRays).
  double coverage = 0;
  int chunksSinceCollected = 0, wholeChunks = 0;
};

// The colours (linear RGB, composited over the background) and opacities of `count` (<= kPacketSize) rays from
// `eye` (world) along the unit vectors `dirs`; `offsets` in [0, 1) shift each ray's sample
// positions by a fraction of a step. The rays are traced as one packet, best for neighbouring
// pixels; each colour is what that ray alone would give.
void marchPacket(const MarchScene& scene, const Vec3& eye, const Vec3* dirs, const double* offsets, int count,
                 std::array<float, 4>* colors, MarchScratch& scratch);

// The segment whose sample (with exact boundaries: whose part of a step) is the first along the
// ray to add opacity: what a click on the ray's pixel picks. Nothing if the ray adds none. Marches
// the ray as marchPacket does, so it agrees with the image.
std::optional<uint32_t> firstVisibleSegment(const MarchScene& scene, const Vec3& eye, const Vec3& dir, double offset);

}  // namespace topovol
