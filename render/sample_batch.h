// The marcher's samples over SIMD lanes, eight at a time (Google Highway, dispatched at run time to
// the best instruction set this machine has), where a ray's point samples lie in leaves whose
// voxels all take one table: stepRun places the next sixteen (position, leaf, block position,
// voxel cell bit); those that may be visible wait in a queue of sixteen, and evaluateQueue reads
// them eight lanes at a time (trilinear values, table lookups, Blinn-Phong lighting). Each lane
// repeats the per-sample loop's operations in their order and precision, so that the image is the
// same bits under every instruction set (internal to render/ray_marcher.cpp, which composites the
// queue in order).
#pragma once

#include <array>
#include <cstdint>

#include "render/lighting.h"
#include "render/transfer_table.h"
#include "topology/base/base.h"

namespace topovol::march {

constexpr int kBatchLanes = 8;     // the widest vector used (eight doubles: AVX-512)
constexpr int kBatchSamples = 16;  // samples a run places and the queue holds: a few vectors' worth

// Where a ray's next samples fall: k, k + 1, ... at (k + offset) * step along org + t * d (index
// space) while t < end, each in a leaf of table `table` and within its block (as the marcher's
// insideBlock with `reach`), and the pool they are read from.
struct SampleRun {
  Vec3 org{}, d{};
  double offset = 0, step = 1, end = 0;
  int64_t k = 0;
  uint32_t table = 0;
  std::array<double, 3> dims{};             // of the volume
  std::array<int64_t, 3> leafDims{};
  const int32_t* leafIndex = nullptr;       // BrickPool::leafIndex
  const uint32_t* tableOfLeaf = nullptr;    // MarchScene::tableOfLeaf
  const uint64_t* visibleCells = nullptr;   // all leaves' voxel-cell bits (null: every sample may be visible)
  int border = 1, side = 10, reach = 0;
};

// The first `count` (<= kBatchSamples) samples of a run: their leaves, block positions and, bit j,
// whether sample j's cell may be visible (mayBeVisible).
// (The arrays are left unset: the marcher makes one of each per ray and chunk, and reads only
// the first `count`.)
struct RunSamples {
  int count = 0;
  uint32_t visible = 0;
  alignas(64) std::array<float, kBatchSamples> qx, qy, qz;
  std::array<int32_t, kBatchSamples> leaf;
};

void stepRun(const SampleRun& run, RunSamples& out);

// Visible samples of one ray and one table, in ray order, waiting for their values.
// (Unset past `count`, as RunSamples.)
struct SampleQueue {
  int count = 0;
  uint32_t table = 0;
  alignas(64) std::array<float, kBatchSamples> qx, qy, qz;  // in their leaf's block
  std::array<int32_t, kBatchSamples> leaf;
  std::array<int64_t, kBatchSamples> k;        // the sample's index on the ray
  std::array<int64_t, kBatchSamples> samples;  // the ray's sample count once it was taken
};

// The pool's value blocks (one of the two arrays; bytes with kBlockSlack readable bytes past them),
// indexable in 32 bits (fitsBatches).
struct BatchBlocks {
  const uint8_t* bytes = nullptr;
  const float* floats = nullptr;
  int side = 0;
  int64_t blockSize = 0;
};

struct BatchShading {
  bool on = false;
  Vec3 spacing{1, 1, 1}, towardsLight{1, 0, 0}, halfway{1, 0, 0};
  float ambient = 0, diffuse = 0, specular = 0;
  const SpecularPower* power = nullptr;
};

// Per queued sample: its value, the table's colour and opacity (the colour only where the opacity
// is above 0), and its lighting (when shading, where the opacity is above 0).
struct SampleValues {
  alignas(64) std::array<float, kBatchSamples> value;
  std::array<Rgba, kBatchSamples> color;
  std::array<Lighting, kBatchSamples> light;
};

void evaluateQueue(const SampleQueue& queue, const BatchBlocks& blocks, const TransferTable& table,
                   const BatchShading& shading, SampleValues& out);

// Whether the marcher queues samples (setSimdTarget("none") turns it off), and whether a pool of
// `values` block values can be indexed by the batches.
bool batchesOn();
inline bool fitsBatches(int64_t values) { return values < (int64_t{1} << 31) - 64; }

}  // namespace topovol::march
