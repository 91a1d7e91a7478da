// The segment rule: nearest voxel, or the exact rule's walk of the segment hierarchy.
#include "render/segment_rule.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <tbb/parallel_for.h>

namespace topovol {

void addCornerLabels(BrickPool& pool, const LargeVector<int32_t>& voxelSegment) {
  pool.cornerLabels.resize(pool.leaves.size() * kCornerBlockSize);
  const auto& d = pool.dims;
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    const std::array<int32_t, 3>& o = pool.leaves[c].origin;
    uint32_t* out = pool.cornerLabels.data() + c * kCornerBlockSize;
    for (int z = 0; z < kCornerBlockSide; ++z)
      for (int y = 0; y < kCornerBlockSide; ++y)
        for (int x = 0; x < kCornerBlockSide; ++x) {
          *out++ = uint32_t(voxelSegment[cornerBlockVoxel(d, {o[0], o[1], o[2]}, x, y, z)]);
        }
  });
}

namespace {

// Calls visit(s) for each segment segmentOnPath can return between a != b other than them: those on
// their tree path within kMostWalkSteps (beyond it, it returns a corner's).
template <class F> void forSegmentsBetween(const SegmentHierarchy& h, uint32_t a, uint32_t b, F&& visit) {
  if (!std::isnan(sharedNodeValue(h, a, b))) return;  // neighbours: the path is a, b
  TreePath p;
  if (!treePath(h, a, b, p)) return;
  for (int i = 0; i < p.na; ++i)
    if (p.fromA[i] != a) visit(p.fromA[i]);
  for (int i = 0; i < p.nb; ++i)
    if (p.fromB[i] != b) visit(p.fromB[i]);
  if (p.ancestor) visit(p.meeting);
}

// Calls visit(x, y, z, the 8 corners' labels) for each voxel cell (x, y, z) a sample in a leaf can
// lie in whose corners differ, given label(x, y, z) of the leaf's corner block (each coordinate in
// [0, kCornerBlockSide): voxels from one before the leaf to one after it).
template <class Label, class F> void forMixedCells(Label&& label, F&& visit) {
  for (int z = 0; z < kCornerCells; ++z)
    for (int y = 0; y < kCornerCells; ++y)
      for (int x = 0; x < kCornerCells; ++x) {
        std::array<uint32_t, 8> corner;
        for (int k = 0; k < 8; ++k) corner[k] = label(x + (k & 1), y + (k >> 1 & 1), z + (k >> 2));
        if (std::any_of(corner.begin() + 1, corner.end(), [&](uint32_t s) { return s != corner[0]; }))
          visit(x, y, z, corner);
      }
}

// Whether some pair of distinct corners has a segment of `built` between them.
bool reachesBuilt(const SegmentHierarchy& h, const std::array<uint32_t, 8>& corner, const std::vector<char>& built) {
  bool found = false;
  for (int i = 0; i < 8 && !found; ++i)
    for (int j = i + 1; j < 8 && !found; ++j)
      if (corner[i] != corner[j] && corner[i] != kNoSegment && corner[j] != kNoSegment)
        forSegmentsBetween(h, corner[i], corner[j], [&](uint32_t s) { found |= bool(built[s]); });
  return found;
}

// A leaf's reach: per segment between its cells' corners, the cells' box and value range.
struct Reach {
  uint32_t segment;
  Box3 box;
  float lo, hi;
};

template <class T> std::vector<Reach> reachOfLeaf(const BrickPool& pool, const SegmentHierarchy& h,
                                                  const std::vector<char>& built, size_t leaf, const T* block) {
  std::vector<Reach> out;
  const uint32_t* labels = pool.cornerLabels.data() + leaf * kCornerBlockSize;
  const std::array<int32_t, 3>& o = pool.leaves[leaf].origin;
  const int side = pool.blockSide(), first = pool.border - 1;  // the block index of cell 0
  const auto label = [&](int x, int y, int z) { return labels[x + kCornerBlockSide * (y + kCornerBlockSide * z)]; };
  forMixedCells(label, [&](int x, int y, int z, const std::array<uint32_t, 8>& corner) {
    float lo = INFINITY, hi = -INFINITY;
    for (int k = 0; k < 8; ++k) {
      const float v =
          float(block[(x + first + (k & 1)) + side * ((y + first + (k >> 1 & 1)) + side * (z + first + (k >> 2)))]);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
    const Box3 cell = cornerCellBox(o, x, y, z);
    for (int i = 0; i < 8; ++i)
      for (int j = i + 1; j < 8; ++j) {
        if (corner[i] == corner[j] || corner[i] == kNoSegment || corner[j] == kNoSegment) continue;
        forSegmentsBetween(h, corner[i], corner[j], [&](uint32_t s) {
          if (!built[s]) return;
          auto r = std::find_if(out.begin(), out.end(), [&](const Reach& e) { return e.segment == s; });
          if (r == out.end()) r = out.insert(out.end(), {s, Box3{}, lo, hi});
          r->box.extend(cell.lo, cell.hi);
          r->lo = std::min(r->lo, lo), r->hi = std::max(r->hi, hi);
        });
      }
  });
  return out;
}

// The one table every sample takes in a voxel cell whose corners hold `segments` (distinct, some
// perhaps kNoSegment; used up), or kMixedLeaf.
uint32_t oneTable(const SegmentHierarchy& h, const std::vector<uint32_t>& tableOfSegment,
                  std::vector<uint32_t>& segments) {
  const uint32_t first = tableOf(tableOfSegment, segments[0]);
  if (std::any_of(segments.begin(), segments.end(), [&](uint32_t s) { return tableOf(tableOfSegment, s) != first; }))
    return kMixedLeaf;
  segments.erase(std::remove(segments.begin(), segments.end(), kNoSegment), segments.end());
  bool same = true;
  const bool walked = forSpanningSegments(h, segments, [&](uint32_t s) { same &= tableOfSegment[s] == first; });
  return walked && same ? first : kMixedLeaf;
}

}  // namespace

void addReachBricks(BrickPool& pool, const SegmentHierarchy& h, const std::vector<char>& built) {
  std::vector<std::vector<Brick>> added(pool.leaves.size());
  std::vector<std::vector<const Brick*>> bricksOfLeaf(pool.leaves.size());
  for (const Brick& b : pool.bricks) bricksOfLeaf[b.leaf].push_back(&b);
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    const int64_t at = int64_t(c) * pool.blockSize();
    const std::vector<Reach> reach = pool.bytes8.empty() ? reachOfLeaf(pool, h, built, c, pool.values.data() + at)
                                                         : reachOfLeaf(pool, h, built, c, pool.bytes8.data() + at);
    for (const Reach& r : reach) {
      // Not where the segment's own brick in the leaf finds the leaf already: its box, as the exact
      // bounds widen it (half a voxel), holds the cells.
      const bool found = std::any_of(bricksOfLeaf[c].begin(), bricksOfLeaf[c].end(), [&](const Brick* b) {
        return b->segment == r.segment && b->box.widened(kExactReach).holds(r.box) && b->lo <= r.lo && b->hi >= r.hi;
      });
      if (!found) added[c].push_back({uint32_t(c), r.segment, r.box, r.lo, r.hi, true});
    }
  });
  for (const std::vector<Brick>& bricks : added) pool.bricks.insert(pool.bricks.end(), bricks.begin(), bricks.end());
  std::stable_sort(pool.bricks.begin(), pool.bricks.end(),
                   [](const Brick& a, const Brick& b) { return a.segment < b.segment; });
}

std::vector<char> leavesReaching(const Dims& d, const LargeVector<int32_t>& voxelSegment, const SegmentHierarchy& h,
                                 const std::vector<char>& built) {
  const std::array<int64_t, 3> leaves{(d[0] + 7) / 8, (d[1] + 7) / 8, (d[2] + 7) / 8};
  std::vector<char> out(size_t(leaves[0] * leaves[1] * leaves[2]), 0);
  tbb::parallel_for(int64_t{0}, int64_t(out.size()), [&](int64_t c) {
    const std::array<int64_t, 3> o{c % leaves[0] * 8, c / leaves[0] % leaves[1] * 8, c / (leaves[0] * leaves[1]) * 8};
    const auto label = [&](int x, int y, int z) { return uint32_t(voxelSegment[cornerBlockVoxel(d, o, x, y, z)]); };
    bool found = false;
    forMixedCells(label, [&](int, int, int, const std::array<uint32_t, 8>& corner) {
      found = found || reachesBuilt(h, corner, built);
    });
    out[size_t(c)] = found;
  });
  return out;
}

UniformCells uniformCornerCells(const BrickPool& pool, const SegmentHierarchy& h,
                                const std::vector<uint32_t>& tableOfSegment) {
  UniformCells out;
  out.bits.assign(pool.leaves.size() * kUniformWords, 0);
  out.tableOfLeaf.assign(pool.leaves.size(), kMixedLeaf);
  tbb::parallel_for(size_t{0}, pool.leaves.size(), [&](size_t c) {
    const uint32_t* labels = pool.cornerLabels.data() + c * kCornerBlockSize;
    uint64_t* bits = out.bits.data() + c * kUniformWords;
    std::vector<uint32_t> segments;
    uint32_t leafTable = kMixedLeaf;  // the first cell's table, kMixedLeaf once two differ
    for (int z = 0; z < kCornerCells; ++z)
      for (int y = 0; y < kCornerCells; ++y)
        for (int x = 0; x < kCornerCells; ++x) {
          std::array<uint32_t, 8> corner;
          for (int k = 0; k < 8; ++k)
            corner[k] =
                labels[(x + (k & 1)) + kCornerBlockSide * ((y + ((k >> 1) & 1)) + kCornerBlockSide * (z + (k >> 2)))];
          uint32_t table = tableOf(tableOfSegment, corner[0]);
          if (std::any_of(corner.begin() + 1, corner.end(), [&](uint32_t s) { return s != corner[0]; })) {
            segments.clear();  // (most cells hold one segment)
            for (const uint32_t s : corner)
              if (std::find(segments.begin(), segments.end(), s) == segments.end()) segments.push_back(s);
            table = oneTable(h, tableOfSegment, segments);
          }
          const int i = x + kCornerCells * (y + kCornerCells * z);
          if (table != kMixedLeaf) bits[i >> 6] |= uint64_t{1} << (i & 63);
          if (i == 0) leafTable = table;
          if (table != leafTable) leafTable = kMixedLeaf;
        }
    out.tableOfLeaf[c] = leafTable;
  });
  return out;
}

}  // namespace topovol
