// Which segment a ray sample belongs to: the one place that decides it, by the nearest voxel (the
// original TopoVol) or exactly (by its value and its component within its voxel cell).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "render/grids/segment_volume.h"
#include "topology/base/base.h"
#include "topology/topology.h"

namespace topovol {

constexpr uint32_t kNoTable = UINT32_MAX;        // the table index of hidden segments and of no segment: none
constexpr uint32_t kMixedLeaf = UINT32_MAX - 1;  // a leaf whose voxels take different tables

// The table a segment's samples take (tableOfSegment: segment id -> table index); kNoSegment none.
inline uint32_t tableOf(const std::vector<uint32_t>& tableOfSegment, uint32_t segment) {
  return segment == kNoSegment ? kNoTable : tableOfSegment[segment];
}

// The voxel nearest to index-space position p (inside the volume's box, give or take
// BrickBvh::kBoxMargin), clamped to the volume.
inline std::array<int64_t, 3> nearestVoxel(const BrickPool& pool, const std::array<double, 3>& p) {
  std::array<int64_t, 3> v;
  for (int a = 0; a < 3; ++a) {
    // p > -1.5, so truncation floors (and is cheaper than floor()).
    const int64_t nearest = static_cast<int64_t>(p[a] + 1.5) - 1;
    v[a] = nearest < 0 ? 0 : (nearest >= pool.dims[a] ? pool.dims[a] - 1 : nearest);
  }
  return v;
}

// The leaf holding voxel v, or -1 if no shown segment has a voxel there.
inline int32_t leafOf(const BrickPool& pool, const std::array<int64_t, 3>& v) {
  return pool.leafIndex[(v[0] >> 3) + pool.leafDims[0] * ((v[1] >> 3) + pool.leafDims[1] * (v[2] >> 3))];
}

// The nearest-voxel rule of the original TopoVol: a sample takes the segment of the voxel nearest
// to it, `v`, which lies in `leaf`.
inline uint32_t nearestVoxelSegment(const BrickPool& pool, uint32_t leaf, const std::array<int64_t, 3>& v) {
  return pool.label(leaf, int(v[0] & 7), int(v[1] & 7), int(v[2] & 7));
}

// Voxel cells a sample in a leaf can lie in, per axis (the leaf's 8 voxels and the one before),
// and per leaf the words of a bit set over them.
constexpr int kCornerCells = kBrickSide + 1;
constexpr int kUniformWords = (kCornerCells * kCornerCells * kCornerCells + 63) / 64;

// Voxel cell (x, y, z) of the leaf at `origin` (each in [0, kCornerCells)): between voxels
// origin - 1 + (x, y, z) and origin + (x, y, z).
inline Box3 cornerCellBox(const std::array<int32_t, 3>& origin, int x, int y, int z) {
  Box3 box;
  box.extend({float(origin[0] + x - 1), float(origin[1] + y - 1), float(origin[2] + z - 1)},
             {float(origin[0] + x), float(origin[1] + y), float(origin[2] + z)});
  return box;
}

// The voxel at (x, y, z) of the corner block of the leaf at `origin` (one voxel before the leaf
// to one after it), clamped to a volume of `dims`, as an index (x fastest).
inline size_t cornerBlockVoxel(const std::array<int64_t, 3>& dims, const std::array<int64_t, 3>& origin, int x, int y,
                               int z) {
  const int64_t vx = std::clamp<int64_t>(origin[0] + x - 1, 0, dims[0] - 1);
  const int64_t vy = std::clamp<int64_t>(origin[1] + y - 1, 0, dims[1] - 1);
  const int64_t vz = std::clamp<int64_t>(origin[2] + z - 1, 0, dims[2] - 1);
  return size_t(vx + dims[0] * (vy + dims[1] * vz));
}

// A walk over the hierarchy longer than this gives up (forSpanningSegments).
constexpr int kMostSpanSteps = 4096;

// Calls visit(s) once for each segment on the tree paths between any two of `segments` (their
// spanning subtree, themselves included): the segments the exact rule can give a sample in a voxel
// cell whose corners hold them, as it picks one on the path between two corners' segments. Each
// climbs, deepest first, until all meet or all are roots (which meet at the root node).
// `segments` (distinct, no kNoSegment) is used up. False if the walk was too long.
template <class F> bool forSpanningSegments(const SegmentHierarchy& h, std::vector<uint32_t>& segments, F&& visit) {
  for (const uint32_t s : segments) visit(s);
  for (int steps = 0; segments.size() > 1; ++steps) {
    if (steps > kMostSpanSteps) return false;
    const auto deepest = std::max_element(segments.begin(), segments.end(),
                                          [&](uint32_t a, uint32_t b) { return h.depth[a] < h.depth[b]; });
    const uint32_t parent = h.parent[*deepest];
    if (parent == kNoParent) break;  // every one a root
    segments.erase(deepest);
    if (std::find(segments.begin(), segments.end(), parent) == segments.end()) {
      segments.push_back(parent);
      visit(parent);
    }
  }
  return true;
}

// Where the exact rule needs no walk. `bits`: per leaf, kUniformWords words, bit i set where every
// sample in voxel cell i takes one table (tableOfSegment: segment id -> table): the segments of its
// eight corners and those between them in the hierarchy all take it. `tableOfLeaf`: per leaf, the
// table all its cells take, or kMixedLeaf.
struct UniformCells {
  std::vector<uint64_t> bits;
  std::vector<uint32_t> tableOfLeaf;
};
UniformCells uniformCornerCells(const BrickPool& pool, const SegmentHierarchy& h,
                                const std::vector<uint32_t>& tableOfSegment);

// Two corners of a voxel cell (bit 0 = +x, 1 = +y, 2 = +z) reached from the point at `u` (in
// [0, 1]^3) by paths in the cell along which the trilinear interpolant never rises (low) or never
// falls (high): as it is linear along each axis, along x to the face where it is lower (higher),
// along y on that face, along z on that edge. So each lies in the point's component of {g <= f}
// (or {g >= f}) within the cell, which value alone cannot tell next to a face or body saddle. Ties
// go to the corner earlier (low) or later in the vertex order, as it breaks them.
struct CellCorners {
  int low, high;
};
inline CellCorners monotoneCorners(const std::array<float, 8>& c, const std::array<float, 3>& u) {
  const float v = u[1], w = u[2];
  // Every difference first (straight-line code), then the choices.
  std::array<float, 4> alongZ;  // on the edges at (x, y) = corner k & 3
  for (int k = 0; k < 4; ++k) alongZ[k] = c[k + 4] - c[k];
  const std::array<float, 2> alongY{(1 - w) * (c[2] - c[0]) + w * (c[6] - c[4]),   // on the face x = 0
                                    (1 - w) * (c[3] - c[1]) + w * (c[7] - c[5])};  // x = 1
  const float alongX =
      (1 - w) * ((1 - v) * (c[1] - c[0]) + v * (c[3] - c[2])) + w * ((1 - v) * (c[5] - c[4]) + v * (c[7] - c[6]));
  const int xh = alongX >= 0, xl = 1 - xh;  // a tie sends high to +x and low to -x as well
  const int yh = int(alongY[xh] >= 0) << 1, yl = int(alongY[xl] < 0) << 1;
  const int zh = int(alongZ[xh | yh] >= 0) << 2, zl = int(alongZ[xl | yl] < 0) << 2;
  return {xl | yl | zl, xh | yh | zh};
}

// What decides the exact rule within one voxel cell of a leaf, made once for every sample a ray
// takes there: the one table all its corners take (One: `segment`, any corner's), or two segments,
// one the other's parent, whose shared node decides (Node), or the corner paths (Paths).
struct CellRule {
  enum class Kind : uint8_t { One, Node, Paths };
  int32_t leaf = -1;
  int cell = -1;  // in the leaf's kCornerCells^3 cells
  Kind kind = Kind::One;
  uint32_t segment = kNoSegment, other = kNoSegment;  // Node: the child and its parent
  float node = 0;                                     // Node: their shared node's value
  bool childAbove = false;                            // Node: the child lies above its node
  std::array<uint32_t, 8> labels;                     // Paths: the corners' segments (bit 0 = +x, ...)
  std::array<float, 8> values;                        // Paths: the corners' values
};

// A sample's voxel cell in its leaf: the cell's index, low corner in the corner-label block and in
// the value block (q, the sample's position in the value block), and the sample within it.
struct CellPosition {
  int cell;
  std::array<int, 3> corner, at;
  std::array<float, 3> u;
};
inline CellPosition cellPosition(const BrickPool& pool, const std::array<float, 3>& q) {
  const int first = pool.border - 1;  // the block index of voxel cell 0
  CellPosition out;
  for (int a = 0; a < 3; ++a) {
    // Truncation instead of floor(): they differ only below 0, which the clamp maps to 0 either way.
    out.corner[a] = std::clamp(int(q[a]) - first, 0, kCornerCells - 1);
    out.at[a] = out.corner[a] + first;
    out.u[a] = std::clamp(q[a] - float(out.at[a]), 0.0f, 1.0f);
  }
  out.cell = out.corner[0] + kCornerCells * (out.corner[1] + kCornerCells * out.corner[2]);
  return out;
}

// Voxel cell `corner` of a leaf (its index per axis) as cellPosition gives it (u left at 0).
inline CellPosition cornerCellPosition(const BrickPool& pool, const std::array<int, 3>& corner) {
  const int first = pool.border - 1;  // the block index of voxel cell 0
  return {corner[0] + kCornerCells * (corner[1] + kCornerCells * corner[2]), corner,
          {corner[0] + first, corner[1] + first, corner[2] + first}, {0, 0, 0}};
}

// The segment of corner 0 of voxel cell `corner` of a leaf (its index per axis in the corner-label
// block): where the cell is uniform (uniformCornerCells), it stands for the cell's one table.
inline uint32_t firstCornerSegment(const BrickPool& pool, uint32_t leaf, const std::array<int, 3>& corner) {
  return pool.cornerLabels[size_t(leaf) * kCornerBlockSize + size_t(corner[0]) +
                           size_t(kCornerBlockSide) * (size_t(corner[1]) + size_t(kCornerBlockSide) * size_t(corner[2]))];
}

// Makes `rule` that of the cell at `at` in `leaf` (`block` its value block; `uniform` the leaves' bits from
// uniformCornerCells: where set, any corner's segment stands for the cell's one table).
template <class T> void makeCellRule(const BrickPool& pool, const SegmentHierarchy& h, const uint64_t* uniform,
                                     uint32_t leaf, const T* block, const CellPosition& at, CellRule& rule) {
  rule.leaf = int32_t(leaf);
  rule.cell = at.cell;
  const uint32_t* labels = pool.cornerLabels.data() + size_t(leaf) * kCornerBlockSize;
  const std::array<int, 3>& c = at.corner;
  auto label = [&](int k) {
    return labels[(c[0] + (k & 1)) +
                  kCornerBlockSide * ((c[1] + ((k >> 1) & 1)) + kCornerBlockSide * (c[2] + (k >> 2)))];
  };
  rule.kind = CellRule::Kind::One;
  rule.segment = firstCornerSegment(pool, leaf, c);
  if ((uniform[size_t(leaf) * kUniformWords + size_t(at.cell >> 6)] >> (at.cell & 63)) & 1) return;  // any will do
  for (int k = 0; k < 8; ++k) rule.labels[k] = label(k);
  // Corners of two segments, one the other's parent (most other cells): the node they share decides.
  const std::array<uint32_t, 8>& l = rule.labels;
  uint32_t a = l[0], b = kNoSegment;
  bool two = true;
  for (int k = 1; k < 8; ++k) {
    if (l[k] == a || l[k] == b) continue;
    two &= b == kNoSegment;
    b = l[k];
  }
  if (two && b != kNoSegment && a != kNoSegment && (h.parent[a] == b || h.parent[b] == a)) {
    rule.kind = CellRule::Kind::Node;
    rule.segment = h.parent[a] == b ? a : b;
    rule.other = rule.segment == a ? b : a;
    rule.node = h.saddle[rule.segment];
    rule.childAbove = h.range[rule.segment][0] >= rule.node;
    return;
  }
  rule.kind = CellRule::Kind::Paths;
  const int side = pool.blockSide();
  for (int k = 0; k < 8; ++k)
    rule.values[k] =
        float(block[(at.at[0] + (k & 1)) + side * ((at.at[1] + ((k >> 1) & 1)) + side * (at.at[2] + (k >> 2)))]);
}

// The exact rule in a cell: a sample of value f at u in it takes the segment at f on the tree path
// between the segments of two corners of the cell: one it reaches in the cell without rising above
// f and one without falling below (monotoneCorners; segmentOnPath). So where a cell's corners
// belong to segments joined at a node, the boundary between them is the isosurface of that node's
// value, and where two branches above one saddle meet in a cell (a face or body saddle) it is the
// separatrix between them.
inline uint32_t segmentInCell(const CellRule& rule, const SegmentHierarchy& h, const std::array<float, 3>& u, float f) {
  if (rule.kind == CellRule::Kind::One) return rule.segment;
  if (rule.kind == CellRule::Kind::Node) return (f > rule.node) == rule.childAbove ? rule.segment : rule.other;
  const CellCorners reached = monotoneCorners(rule.values, u);
  const uint32_t low = rule.labels[reached.low], high = rule.labels[reached.high];
  if (low == high || high == kNoSegment) return low;
  if (low == kNoSegment) return high;
  return segmentOnPath(h, low, high, f, f - rule.values[reached.low] <= rule.values[reached.high] - f ? low : high);
}

// The exact rule for a sample of value f whose nearest voxel lies in `leaf`: `block` is the leaf's
// value block (BrickPool::blockSide()^3) and q the sample's position in it (as the marcher computes
// it for interpolation). `cache` holds the rule of the cell the previous sample was in, and is
// remade when this one lies in another. Inlined: it runs for every sample in a mixed leaf.
template <class T> [[gnu::always_inline]] inline uint32_t exactSegment(const BrickPool& pool, const SegmentHierarchy& h,
                                                                       const uint64_t* uniform, uint32_t leaf,
                                                                       const T* block, const std::array<float, 3>& q,
                                                                       float f, CellRule& cache) {
  const CellPosition at = cellPosition(pool, q);
  if (cache.cell != at.cell || cache.leaf != int32_t(leaf)) makeCellRule(pool, h, uniform, leaf, block, at, cache);
  return segmentInCell(cache, h, at.u, f);
}
template <class T> uint32_t exactSegment(const BrickPool& pool, const SegmentHierarchy& h, const uint64_t* uniform,
                                         uint32_t leaf, const T* block, const std::array<float, 3>& q, float f) {
  CellRule rule;
  return exactSegment(pool, h, uniform, leaf, block, q, f, rule);
}

// Fills pool.cornerLabels from every voxel's segment id.
void addCornerLabels(BrickPool& pool, const LargeVector<int32_t>& voxelSegment);

// How far beyond its voxels' boxes a sample can take a segment under the exact rule: to the
// neighbouring voxel's centre.
constexpr float kExactReach = 0.5f;

// A sample in a voxel cell can take a segment between its corners' in the hierarchy (segmentOnPath),
// which may have no voxel in the sample's leaf: for each such segment of `built` and leaf without a
// brick of it there, adds a brick over the cells that can give it (box: the cells; lo, hi: their
// corners' values), so that Embree finds the leaf whenever the segment is shown. Keeps the bricks
// grouped by segment. Needs pool.cornerLabels.
void addReachBricks(BrickPool& pool, const SegmentHierarchy& h, const std::vector<char>& built);

// Per 8^3 region of the volume (x fastest), whether a sample in it can take a segment of `built`
// between two corners of its voxel cell that are of other segments: such a leaf must be in the
// pool for addReachBricks to find it even when no voxel of a built segment lies near it.
std::vector<char> leavesReaching(const Dims& dims, const LargeVector<int32_t>& voxelSegment, const SegmentHierarchy& h,
                                 const std::vector<char>& built);

}  // namespace topovol
