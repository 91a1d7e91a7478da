// The per-ray march: chunks of the ray's bricks, samples, the segment rule, compositing, shading.
#include "render/ray_marcher.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <tuple>
#include <type_traits>
#include <utility>

#include "render/ray_clip.h"
#include "render/ray_sample.h"
#include "render/sample_batch.h"
#include "render/segment_rule.h"
#include "render/step_split.h"
#include "render/visible_cells.h"

namespace topovol {

namespace {

using namespace march;

// Whether trilinear() at q, and `reach` voxels either side of it on each axis (the gradient's),
// reads only the block's own values.
inline bool insideBlock(const std::array<float, 3>& q, int side, int reach) {
  const float first = float(reach - 1), last = float(side - 1 - reach);
  return q[0] > first && q[0] < last && q[1] > first && q[1] < last && q[2] > first && q[2] < last;
}

Lighting lightingAt(const Vec3& gradient, const Vec3& halfway, const MarchSettings& s) {
  return blinnPhong(gradient, s.towardsLight, halfway, s.ambient, s.diffuse, s.specular, s.shininess);
}

constexpr double kChunkVoxels = 64;  // the length of a ray's chunk

// A ray from `eye` along `dir` (world), clipped to the volume, in index space.
RayState startRay(const MarchScene& scene, const Vec3& eye, const Vec3& dir, double offset) {
  const MarchSettings& s = scene.settings;
  RayState r;
  for (int a = 0; a < 3; ++a) {
    r.org[a] = (eye[a] - scene.origin[a]) / scene.spacing[a];
    r.d[a] = dir[a] / scene.spacing[a];
  }
  r.offset = offset;
  r.active = clipToVolume(r.org, r.d, scene.pool->dims, r.ta, r.t1) && fitsFloatRay(r.org, r.d, r.t1);
  r.t0 = r.ta;
  r.chunk = kChunkVoxels / length(r.d);
  if (s.shading) {
    const Vec3 h{s.towardsLight[0] - dir[0], s.towardsLight[1] - dir[1], s.towardsLight[2] - dir[2]};
    const double n = length(h);
    r.halfway = n > 0 ? Vec3{h[0] / n, h[1] / n, h[2] / n} : s.towardsLight;
  }
  return r;
}

// Where samples keep the leaf they are in: the points whose nearest voxel (nearestVoxel's rounding
// and clamping) lies in leaf region c, as bounds on p + 1.5 per axis. Testing them is cheaper than
// rounding every sample, and agrees with it exactly.
struct LeafRegion {
  std::array<double, 3> lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};  // empty
  LeafRegion() = default;
  LeafRegion(const BrickPool& pool, const std::array<int64_t, 3>& c) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = c[a] == 0 ? -INFINITY : double(kBrickSide * c[a] + 1);
      hi[a] = kBrickSide * (c[a] + 1) >= pool.dims[a] ? INFINITY : double(kBrickSide * (c[a] + 1) + 1);
    }
  }
  // An edge leaf's region reaches to infinity past the volume's faces.
  bool unbounded() const {
    bool out = false;
    for (int a = 0; a < 3; ++a) out |= std::isinf(lo[a]) || std::isinf(hi[a]);
    return out;
  }
  bool contains(const Vec3& p) const {
    bool in = true;
    for (int a = 0; a < 3; ++a) in &= p[a] + 1.5 >= lo[a] && p[a] + 1.5 < hi[a];
    return in;
  }
};

// The leaf a ray's samples are in, and what reading it needs: consecutive samples mostly share one.
template <class T> struct LeafCursor {
  LeafRegion region;
  int32_t leaf = -1;
  Vec3 base{0, 0, 0};  // index-space position of the leaf's block's first value
  const T* block = nullptr;
  uint32_t table = kMixedLeaf;  // the leaf's
  bool edge = false;            // region.unbounded()

  void moveTo(const BrickPool& pool, const T* blocks, const uint32_t* tablesOfLeaves, const Vec3& p) {
    const std::array<int64_t, 3> v = nearestVoxel(pool, p);
    region = LeafRegion(pool, {v[0] >> 3, v[1] >> 3, v[2] >> 3});
    edge = region.unbounded();
    leaf = leafOf(pool, v);
    if (leaf < 0) return;
    const Leaf& c = pool.leaves[leaf];
    for (int a = 0; a < 3; ++a) base[a] = double(c.origin[a] - pool.border);
    block = blocks + int64_t(leaf) * pool.blockSize();
    table = tablesOfLeaves[leaf];
  }
};

// Adds a sample (or part of a step) to the ray, front to back.
[[gnu::always_inline]] inline void composite(RayState& r, const Rgba& part, const Lighting& light, bool shading) {
  if (!(part.alpha > 0)) return;
  const std::array<float, 3> rgb = shading ? light.apply(part.rgb) : part.rgb;
  const float weight = (1 - r.alpha) * part.alpha;
  for (int c = 0; c < 3; ++c) r.color[c] += weight * rgb[c];
  r.alpha += weight;
}

// Reads the queued samples (SIMD) and composites them in order. If the ray turns opaque at one,
// leaves the ray as if the samples after it were never taken (r.k just past it) and returns true.
template <bool exact>
bool compositeQueue(const MarchScene& scene, RayState& r, const march::SampleQueue& queue,
                    const march::BatchBlocks& blocks, const march::BatchShading& shading, int64_t& samples) {
  const MarchSettings& s = scene.settings;
  march::SampleValues values;
  march::evaluateQueue(queue, blocks, (*scene.tables)[queue.table], shading, values);
  for (int j = 0; j < queue.count; ++j) {
    composite(r, values.color[j], values.light[j], s.shading);
    if (r.alpha < s.termination) continue;
    r.k = queue.k[j] + 1;
    samples = queue.samples[j];
    if constexpr (exact)
      r.last.set(queue.k[j], queue.table, values.value[j], {queue.qx[j], queue.qy[j], queue.qz[j]}, queue.leaf[j],
                 kSegmentNotRead);
    return true;
  }
  const int last = queue.count - 1;
  if (exact && r.last.k == queue.k[last]) r.last.value = values.value[last];
  return false;
}

// Takes a run's samples (all in leaves of table `table`): counts them, queues those that may be
// visible (reading the queue when it is full) and leaves r.k and r.last at the last. True if the
// ray turned opaque at a queued one (then compositeQueue left the ray at that one).
template <bool exact, class Flush>
bool queueRun(RayState& r, const march::RunSamples& lanes, uint32_t table, march::SampleQueue& queue,
              int64_t& samples, Flush&& flush) {
  const int64_t first = r.k;
  const int last = lanes.count - 1;
  // (A queued sample's value is filled in when the queue is read.)
  if constexpr (exact)
    r.last.set(first + last, table, NAN, {lanes.qx[last], lanes.qy[last], lanes.qz[last]}, lanes.leaf[last],
               kSegmentNotRead);
  const int64_t before = samples;
  samples += lanes.count;
  r.k = first + last;
  for (uint32_t visible = lanes.visible; visible; visible &= visible - 1) {
    const int j = int(__builtin_ctz(visible)), i = queue.count++;
    queue.qx[i] = lanes.qx[j], queue.qy[i] = lanes.qy[j], queue.qz[i] = lanes.qz[j];
    queue.leaf[i] = lanes.leaf[j], queue.k[i] = first + j, queue.samples[i] = before + j + 1, queue.table = table;
    if (queue.count == march::kBatchSamples && flush()) return true;
  }
  return false;
}

// Composites the samples of `spans` into the ray. Samples sit at (k + offset) * step whatever the
// spans, so skipping moves none of them: outside the spans no sample has a visible owner, and the
// image is the same with skipping off. Pre-integrated (`integrated`), each sample composites the
// step that ends at it. Returns the samples taken inside shown segments.
template <bool exact, bool integrated, class T>
int64_t marchSpans(const MarchScene& scene, RayState& r, const std::vector<std::array<double, 2>>& spans,
                   const T* blocks) {
  const BrickPool& pool = *scene.pool;
  const MarchSettings& s = scene.settings;
  const int side = pool.blockSide();
  const TransferTable* tables = scene.tables->data();
  const uint32_t* tablesOfLeaves = scene.tableOfLeaf->data();
  int64_t samples = 0;
  LeafCursor<T> at;
  CellRule cell;  // the exact rule's, of the cell the last sample was in
  // Skipping off marches every sample: the baseline that shows the skipping changes no pixel.
  const uint64_t* visible = s.skipping && scene.visibleCells ? scene.visibleCells->data() : nullptr;
  const bool batches = march::batchesOn() && march::fitsBatches(pool.blockSize() * int64_t(pool.leaves.size()));
  const march::BatchShading shading{s.shading, scene.spacing, s.towardsLight, r.halfway, s.ambient,
                                    s.diffuse, s.specular, &s.shininess};
  march::BatchBlocks batchBlocks;
  if constexpr (std::is_same_v<T, uint8_t>) batchBlocks.bytes = blocks; else batchBlocks.floats = blocks;
  batchBlocks.side = side, batchBlocks.blockSize = pool.blockSize();
  march::SampleQueue queue;
  march::RunSamples lanes;
  march::SampleRun run;  // (the ray's part; each run's start, end and table below)
  run.org = r.org, run.d = r.d, run.offset = r.offset, run.step = s.step;
  for (int a = 0; a < 3; ++a) run.dims[a] = double(pool.dims[a]);
  run.leafDims = pool.leafDims, run.leafIndex = pool.leafIndex.data(), run.tableOfLeaf = tablesOfLeaves;
  run.visibleCells = visible, run.border = pool.border, run.side = side, run.reach = s.shading ? 1 : 0;
  auto flush = [&] {  // true: the ray turned opaque at a queued sample
    const bool opaque = compositeQueue<exact>(scene, r, queue, batchBlocks, shading, samples);
    queue.count = 0;
    return opaque;
  };
  for (const auto& [enter, exit] : spans) {
    r.k = std::max(r.k, int64_t(std::ceil(enter / s.step - r.offset)));
    // With exact boundaries one sample past the span too: the step leaving a segment is split. Not
    // past the volume: a sample there would take the segment of the clamped corners beyond its face.
    const double end = exact ? std::min(exit + s.step, r.t1) : exit;
    for (double t = (double(r.k) + r.offset) * s.step; t < end && r.alpha < s.termination;
         t = (double(++r.k) + r.offset) * s.step) {
      const Vec3 p = pointAt(r, t);
      if (!at.region.contains(p)) at.moveTo(pool, blocks, tablesOfLeaves, p);
      const int32_t leaf = at.leaf;
      const uint32_t tableOfLeaf = at.table;
      const T* block = at.block;
      // Visible samples of leaves that take one table (point samples; with exact boundaries where
      // the step into them stays in that table, so none is split) wait in the queue; any other
      // sample is marched after the queue is read.
      const bool queueable = !integrated && batches && leaf >= 0 && tableOfLeaf < kMixedLeaf &&
                             (!exact || (r.last.k == r.k - 1 && r.last.table == tableOfLeaf));
      if (queue.count && (!queueable || tableOfLeaf != queue.table) && flush()) break;
      if (queueable) {
        run.k = r.k, run.end = end, run.table = tableOfLeaf;
        march::stepRun(run, lanes);
        if (lanes.count > 0) {
          at.region = LeafRegion();  // (the run may have left the leaf: find the next sample's afresh)
          if (queueRun<exact>(r, lanes, tableOfLeaf, queue, samples, flush)) break;
          continue;
        }
        if (queue.count && flush()) break;  // (none taken: the sample is marched below)
      }
      // (Pre-integrated with exact boundaries, a hidden leaf's samples are read as probe() would
      // read them, so that the step after one is split alike whether or not it was skipped.)
      const bool leaving = exact && (integrated || (r.last.k == r.k - 1 && r.last.table != kNoTable));
      if (leaf < 0 || (tableOfLeaf == kNoTable && !leaving)) continue;
      // Within the block, float holds the position to 1e-6 voxels.
      const std::array<float, 3> q{float(p[0] - at.base[0]), float(p[1] - at.base[1]), float(p[2] - at.base[2])};
      // Past the volume's faces (the exact rule's sample after a span, a huge step) a sample can
      // lie beyond its leaf's block: it has nothing to read.
      if (at.edge && !insideBlock(q, side, s.shading ? 1 : 0)) continue;
      // A sample its leaf's table cannot make visible contributes nothing; with exact boundaries
      // only where the step from the previous sample stays in that table (no split to draw). The
      // next sample reads its value afresh if it needs it.
      if (visible && tableOfLeaf < kMixedLeaf &&
          !mayBeVisible(visible + int64_t(leaf) * kUniformWords, pool.border, q[0], q[1], q[2]) &&
          (!exact || (r.last.k == r.k - 1 && r.last.table == tableOfLeaf))) {
        if constexpr (exact || integrated) r.last.set(r.k, tableOfLeaf, NAN, q, leaf, kSegmentNotRead);
        ++samples;
        continue;
      }
      // With exact boundaries likewise a sample in a mixed leaf's voxel cell of one table that
      // cannot be visible (clearMixedLeafCells), where the step stays in that table.
      if constexpr (exact && !integrated) {
        if (visible && tableOfLeaf == kMixedLeaf &&
            !mayBeVisible(visible + int64_t(leaf) * kUniformWords, pool.border, q[0], q[1], q[2])) {
          const uint32_t cellTable =
              tableOf(*scene.tableOfSegment, firstCornerSegment(pool, uint32_t(leaf), cellPosition(pool, q).corner));
          if (r.last.k == r.k - 1 && r.last.table == cellTable) {
            r.last.set(r.k, cellTable, NAN, q, leaf, kSegmentNotRead);
            samples += cellTable != kNoTable;
            continue;
          }
        }
      }
      const float value = trilinear(block, side, q[0], q[1], q[2]);
      uint32_t table = tableOfLeaf, segment = kSegmentNotRead;
      if (table == kMixedLeaf) {  // (kNoTable passes through: only the split can draw)
        segment = exact ? exactSegmentAt(scene, leaf, blocks, q, value, cell)
                        : nearestVoxelSegment(pool, uint32_t(leaf), nearestVoxel(pool, p));
        table = tableOf(*scene.tableOfSegment, segment);
      }
      Rgba sample, before;
      if constexpr (integrated) {
        std::tie(before, sample) = integratedStep<exact>(scene, r, table, segment, leaf, blocks, q, value);
      } else {
        sample = table == kNoTable ? Rgba{} : tables[table].lookup(value);
        if constexpr (exact) before = splitStep(scene, r, table, segment, leaf, blocks, q, value, sample);
      }
      if constexpr (exact || integrated) r.last.set(r.k, table, value, q, leaf, segment);
      if (table == kNoTable && !(before.alpha > 0)) continue;
      ++samples;
      if (!(before.alpha > 0) && !(sample.alpha > 0)) continue;
      const Lighting light = s.shading ? lightingAt(gradientAt(block, side, q, scene.spacing), r.halfway, s) : Lighting{};
      composite(r, before, light, s.shading);  // the split step's first part, if any
      composite(r, sample, light, s.shading);
    }
    if (queue.count) flush();
    if (r.alpha >= s.termination) break;
  }
  return samples;
}

// The marcher for the scene's rule, classification and value type, so that none costs a test per
// sample.
template <bool exact, bool integrated>
int64_t marchSpans(const MarchScene& scene, RayState& r, const std::vector<std::array<double, 2>>& spans) {
  const BrickPool& pool = *scene.pool;
  return pool.bytes8.empty() ? marchSpans<exact, integrated>(scene, r, spans, pool.values.data())
                             : marchSpans<exact, integrated>(scene, r, spans, pool.bytes8.data());
}
int64_t marchSpans(const MarchScene& scene, RayState& r, const std::vector<std::array<double, 2>>& spans) {
  if (scene.settings.preintegrated)
    return scene.hierarchy ? marchSpans<true, true>(scene, r, spans) : marchSpans<false, true>(scene, r, spans);
  return scene.hierarchy ? marchSpans<true, false>(scene, r, spans) : marchSpans<false, false>(scene, r, spans);
}

// The share of [ta, tb] that the sorted, disjoint spans cover.
double coverage(const std::vector<std::array<double, 2>>& spans, double ta, double tb) {
  double covered = 0;
  for (const auto& [enter, exit] : spans) covered += std::max(0.0, std::min(exit, tb) - std::max(enter, ta));
  return tb > ta ? covered / (tb - ta) : 1;
}

// Where the collected bricks covered this much of the last collected chunk's rays, collecting the
// next chunks costs more than marching them whole (tooth with every segment shown): the chunks
// marched whole before the next collection double from kFirstWholeChunks to kMostWholeChunks while
// collections find the rays covered. Skipping changes no pixel, so the choice changes none either,
// whatever the thread ran before.
constexpr double kDenseCoverage = 0.85;
constexpr int kFirstWholeChunks = 3, kMostWholeChunks = 24;

// Marches `count` (<= kPacketSize) rays as one packet, chunk by chunk through Embree's bricks
// (with skipping; except chunks after a dense one, marched whole).
void marchRays(const MarchScene& scene, RayState* rays, int count, MarchScratch& scratch) {
  const MarchSettings& s = scene.settings;
  while (true) {
    RayPacket packet;
    bool any = false;
    for (int i = 0; i < count; ++i) {
      RayState& r = rays[i];
      r.active = r.active && r.ta < r.t1 && r.alpha < s.termination;
      packet.active[i] = r.active;
      any |= r.active;
      if (!r.active) continue;
      for (int a = 0; a < 3; ++a) packet.org[i][a] = float(r.org[a]), packet.dir[i][a] = float(r.d[a]);
      packet.tnear[i] = float(r.ta);
      packet.tfar[i] = float(std::min(r.t1, r.ta + r.chunk));
    }
    if (!any) break;
    const bool collect =
        s.skipping && (scratch.coverage < kDenseCoverage || scratch.chunksSinceCollected >= scratch.wholeChunks);
    if (collect) scene.bvh->collect(packet, scratch.hits.data());
    scratch.chunksSinceCollected = collect ? 0 : scratch.chunksSinceCollected + 1;
    double covered = 0;
    int collected = 0;
    for (int i = 0; i < count; ++i) {
      if (!packet.active[i]) continue;
      RayState& r = rays[i];
      const double tb = std::min(r.t1, r.ta + r.chunk);
      if (collect) {
        scratch.leaves += int64_t(scratch.hits[i].leaves.size());
        spansOf(scratch.hits[i].leaves, scratch.spans);
        covered += coverage(scratch.spans, r.ta, tb), ++collected;
      } else {
        scratch.spans.assign(1, {r.ta, tb});
      }
      scratch.samples += marchSpans(scene, r, scratch.spans);
      r.ta = tb;
    }
    if (collect) {
      scratch.coverage = covered / collected;
      const bool dense = scratch.coverage >= kDenseCoverage;
      scratch.wholeChunks = dense ? std::clamp(2 * scratch.wholeChunks, kFirstWholeChunks, kMostWholeChunks) : 0;
    }
  }
}

// The segment sample k of a ray takes under the scene's rule, read afresh, and the sample.
template <class T> std::pair<uint32_t, RayState::Sample> segmentOfSample(const MarchScene& scene, const RayState& r,
                                                                         int64_t k, const T* blocks) {
  const double t = (double(k) + r.offset) * scene.settings.step;
  const Vec3 p = pointAt(r, t);
  const PointRead read = t < r.t0 ? PointRead{} : readPoint(*scene.pool, p, blocks);
  if (read.leaf < 0) return {kNoSegment, {k, kNoTable, 0, {}, -1}};
  const uint32_t segment = scene.hierarchy
                               ? exactSegmentAt(scene, read.leaf, blocks, read.q, read.value)
                               : nearestVoxelSegment(*scene.pool, uint32_t(read.leaf), nearestVoxel(*scene.pool, p));
  return {segment, {k, tableOf(*scene.tableOfSegment, segment), read.value, read.q, read.leaf, segment}};
}

// Of a ray stopped at sample k by its first opacity: the segment that gave it. With exact
// boundaries that is the previous sample's where the step from it was split and its part is the
// visible one.
template <class T> uint32_t visibleSegment(const MarchScene& scene, const RayState& r, int64_t k, const T* blocks) {
  const auto [segment, sample] = segmentOfSample(scene, r, k, blocks);
  if (!scene.hierarchy) return segment;
  const auto [previousSegment, previous] = segmentOfSample(scene, r, k - 1, blocks);
  if (previous.table == kNoTable) return segment;
  if (const auto split = boundaryInStep(scene, r, previous, k, sample.table, sample.leaf, blocks, sample.q,
                                        sample.value, segment))
    if (beforeBoundary(scene, previous, split->first, split->second).alpha > 0) return previousSegment;
  return segment;
}

}  // namespace

void marchPacket(const MarchScene& scene, const Vec3& eye, const Vec3* dirs, const double* offsets, int count,
                 std::array<float, 4>* colors, MarchScratch& scratch) {
  const MarchSettings& s = scene.settings;
  std::array<RayState, kPacketSize> rays;
  for (int i = 0; i < count; ++i) rays[i] = startRay(scene, eye, dirs[i], offsets[i]);
  marchRays(scene, rays.data(), count, scratch);
  for (int i = 0; i < count; ++i) {
    for (int c = 0; c < 3; ++c) colors[i][c] = rays[i].color[c] + (1 - rays[i].alpha) * s.background[c];
    colors[i][3] = rays[i].alpha;
  }
}

std::optional<uint32_t> firstVisibleSegment(const MarchScene& scene, const Vec3& eye, const Vec3& dir, double offset) {
  MarchScene first = scene;
  first.settings.termination = std::numeric_limits<float>::denorm_min();  // stops at the first opacity
  // Every corner read: the shortcut for cells whose corners take one table may name another
  // segment of that table's group.
  const std::vector<uint64_t> noUniformCells(scene.pool->leaves.size() * kUniformWords, 0);
  if (scene.hierarchy) first.uniformCorners = &noUniformCells;
  RayState r = startRay(first, eye, dir, offset);
  MarchScratch scratch;
  marchRays(first, &r, 1, scratch);
  if (!(r.alpha > 0)) return std::nullopt;
  const BrickPool& pool = *scene.pool;
  const int64_t k = r.k - 1;  // the marcher stepped on past the sample that stopped it
  return pool.bytes8.empty() ? visibleSegment(first, r, k, pool.values.data())
                             : visibleSegment(first, r, k, pool.bytes8.data());
}

}  // namespace topovol
