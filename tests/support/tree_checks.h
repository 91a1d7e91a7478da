// Invariants every augmented tree and segmentation must satisfy, checked by brute force.
#pragma once

#include <catch2/catch.hpp>

#include <array>
#include <deque>

#include "topology/grid_mesh.h"
#include "topology/topology.h"

namespace topovol::test {

// Calls f(u) for the voxels sharing a cell with v (26 neighbours): in the trilinear interpolant a
// sublevel set's voxels connect through faces and cells, not only along the grid's edges.
template <class F> void forEachCellNeighbor(const Dims& dims, int32_t v, F&& f) {
  const GridMesh mesh(dims);
  const auto [x, y, z] = mesh.coordinates(v);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int64_t nx = x + dx, ny = y + dy, nz = z + dz;
        if ((dx || dy || dz) && nx >= 0 && ny >= 0 && nz >= 0 && nx < dims[0] && ny < dims[1] && nz < dims[2])
          f(static_cast<int32_t>(nx + dims[0] * (ny + dims[1] * nz)));
      }
}

// True if the voxels with label[v] == id are connected under the mesh (TTK's triangulation, or
// for the trilinear mesh any two voxels of a cell).
template <class Labels> bool isConnected(const Dims& dims, const Labels& label, int64_t id,
                                         MeshConvention convention = MeshConvention::Freudenthal) {
  const GridMesh mesh(dims);
  const int32_t n = mesh.vertexCount();
  int32_t start = -1;
  int64_t total = 0;
  for (int32_t v = 0; v < n; ++v)
    if (static_cast<int64_t>(label[v]) == id) {
      if (start < 0) start = v;
      ++total;
    }
  if (start < 0) return false;
  std::vector<uint8_t> seen(n, 0);
  std::deque<int32_t> queue{start};
  seen[start] = 1;
  int64_t reached = 0;
  while (!queue.empty()) {
    const int32_t v = queue.front();
    queue.pop_front();
    ++reached;
    auto visit = [&](int32_t u) {
      if (!seen[u] && static_cast<int64_t>(label[u]) == id) {
        seen[u] = 1;
        queue.push_back(u);
      }
    };
    if (convention == MeshConvention::Trilinear)
      forEachCellNeighbor(dims, v, visit);
    else
      mesh.forEachNeighbor(v, visit);
  }
  return reached == total;
}

// Merge trees: the voxels of each arc and of everything hanging from it (below it in a join tree,
// above it in a split tree) form one sublevel (superlevel) set component, so they are connected
// under the mesh. (A single arc's voxels need not be: a thin shell of values between two saddles
// holds scattered voxels, in TTK's segmentation as in ours.) `labels` gives each voxel's arc or
// segment, and ends[k] the lower and upper node of arc or segment k.
template <class Labels> void checkSubtreesConnected(const Dims& dims, TreeType type, const Labels& labels,
                                                    const std::vector<std::array<int32_t, 2>>& ends,
                                                    MeshConvention convention = MeshConvention::Freudenthal) {
  REQUIRE(type != TreeType::Contour);
  const bool join = type == TreeType::Join;
  // Each arc's parent: the arc leaving its root-side node towards the root.
  std::vector<int32_t> parent(ends.size(), -1);
  for (std::size_t k = 0; k < ends.size(); ++k)
    for (std::size_t j = 0; j < ends.size(); ++j)
      if ((join ? ends[j][0] == ends[k][1] : ends[j][1] == ends[k][0]) && j != k) parent[k] = static_cast<int32_t>(j);
  const int64_t n = dims[0] * dims[1] * dims[2];
  std::vector<uint8_t> inside(n);
  for (std::size_t k = 0; k < ends.size(); ++k) {
    for (int64_t v = 0; v < n; ++v) {
      int32_t a = static_cast<int32_t>(labels[v]);
      while (a >= 0 && a != static_cast<int32_t>(k)) a = parent[a];
      inside[v] = a >= 0;
    }
    CHECK(isConnected(dims, inside, 1, convention));
  }
}

inline std::vector<std::array<int32_t, 2>> arcEnds(const Tree& tree) {
  std::vector<std::array<int32_t, 2>> ends;
  for (const auto& a : tree.arcs) ends.push_back({a.lowerNode, a.upperNode});
  return ends;
}

inline std::vector<std::array<int32_t, 2>> segmentEnds(const Segmentation& s) {
  std::vector<std::array<int32_t, 2>> ends;
  for (const auto& seg : s.segments) ends.push_back({seg.lowerNode, seg.upperNode});
  return ends;
}

// Tree invariants: a tree (arcs = nodes - 1), every vertex on one arc, counts add up, arcs rise,
// regular values inside their arc's range, node degrees match the arcs; for merge trees,
// connected subtrees. Saddle nodes of the trilinear mesh are no voxels.
inline void checkTree(const Volume& volume, const Tree& tree, MeshConvention convention = MeshConvention::Freudenthal) {
  const int64_t n = volume.voxelCount();
  REQUIRE(static_cast<int64_t>(tree.vertexArc.size()) == n);
  if (n == 1) {
    CHECK(tree.nodes.size() == 1);
    CHECK(tree.arcs.size() == 1);
    return;
  }
  REQUIRE(tree.arcs.size() + 1 == tree.nodes.size());
  std::vector<int> up(tree.nodes.size(), 0), down(tree.nodes.size(), 0);
  int64_t regular = 0;
  for (const TreeArc& a : tree.arcs) {
    REQUIRE(a.lowerNode < a.upperNode);  // nodes are in vertex order
    ++up[a.lowerNode];
    ++down[a.upperNode];
  }
  for (const int64_t count : regularCounts(tree, n)) regular += count;
  int64_t voxelNodes = 0;
  for (const TreeNode& node : tree.nodes) voxelNodes += node.vertex < n;
  CHECK(regular + voxelNodes == n);
  for (std::size_t k = 0; k < tree.nodes.size(); ++k) {
    CHECK(tree.nodes[k].upDegree == up[k]);
    CHECK(tree.nodes[k].downDegree == down[k]);
    CHECK(tree.nodes[k].type == classifyNode(down[k], up[k]));
    if (k > 0) CHECK(tree.nodes[k - 1].value <= tree.nodes[k].value);
    CHECK(std::isfinite(tree.nodes[k].value));
  }
  // Each arc's statistics, voxel by voxel.
  std::vector<RegionStats> stats(tree.arcs.size());
  for (int64_t v = 0; v < n; ++v) {
    const int32_t a = tree.vertexArc[v];
    REQUIRE(a >= 0);
    REQUIRE(a < static_cast<int32_t>(tree.arcs.size()));
    const double value = volume.valueAt(v);
    CHECK(value >= tree.nodes[tree.arcs[a].lowerNode].value);
    CHECK(value <= tree.nodes[tree.arcs[a].upperNode].value);
    const Dims& d = volume.dims;
    const std::array<int32_t, 3> p{int32_t(v % d[0]), int32_t(v / d[0] % d[1]), int32_t(v / (d[0] * d[1]))};
    stats[a].add({1, value, value, p, p});
  }
  int wrongStats = 0;
  for (std::size_t a = 0; a < tree.arcs.size(); ++a) {
    const RegionStats &want = stats[a], &got = tree.arcs[a].stats;
    wrongStats += got.voxelCount != want.voxelCount ||
                  (want.voxelCount > 0 && (got.valueMin != want.valueMin || got.valueMax != want.valueMax ||
                                           got.bboxMin != want.bboxMin || got.bboxMax != want.bboxMax));
  }
  CHECK(wrongStats == 0);
  if (tree.type != TreeType::Contour)
    checkSubtreesConnected(volume.dims, tree.type, tree.vertexArc, arcEnds(tree), convention);
}

// Segmentation invariants: ids dense, every voxel in one segment, counts and value ranges match.
inline void checkSegmentation(const Volume& volume, const Segmentation& s) {
  const int64_t n = volume.voxelCount();
  REQUIRE(static_cast<int64_t>(s.voxelSegment.size()) == n);
  std::vector<int64_t> count(s.segments.size(), 0);
  std::vector<double> lo(s.segments.size(), INFINITY), hi(s.segments.size(), -INFINITY);
  for (int64_t v = 0; v < n; ++v) {
    const uint32_t id = s.voxelSegment[v];
    REQUIRE(id < s.segments.size());
    ++count[id];
    lo[id] = std::min(lo[id], volume.valueAt(v));
    hi[id] = std::max(hi[id], volume.valueAt(v));
  }
  for (std::size_t k = 0; k < s.segments.size(); ++k) {
    CHECK(count[k] == s.segments[k].stats.voxelCount);
    if (count[k] == 0) continue;  // an arc between two nodes that belong to other arcs
    CHECK(lo[k] == s.segments[k].stats.valueMin);
    CHECK(hi[k] == s.segments[k].stats.valueMax);
  }
}

}  // namespace topovol::test
