// Embree's part: one user geometry per segment, made of the boxes of the segment's bricks, so a ray
// finds every brick it crosses in one traversal and the marcher samples only inside them. Showing
// or hiding a segment enables or disables its geometry; nothing is rebuilt.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/brick_pool.h"

namespace topovol {

struct CellHit {
  float enter = 0, exit = 0;  // the union of the ray intervals inside the cell's visible bricks
  uint32_t cell = 0;          // index into BrickPool::cells
};

// What one ray collects: each cell once, however many segments' bricks it crosses there (a cell
// of a noisy field holds dozens). Reused from ray to ray, so collecting allocates nothing.
struct RayHits {
  std::vector<CellHit> cells;
  std::vector<int32_t> slot;  // per pool cell: its index in `cells`, or -1

  void clear() {
    for (const CellHit& h : cells) slot[h.cell] = -1;
    cells.clear();
  }
};

class BrickBvh {
 public:
  // One geometry per segment of the bricks b with include[b] (bricks that can add nothing, such as
  // those the transfer function makes transparent, are left out). Keeps a reference to `pool`,
  // which must outlive this. All segments start visible.
  BrickBvh(const BrickPool& pool, const std::vector<char>& include);
  BrickBvh(BrickBvh&&) noexcept;
  BrickBvh& operator=(BrickBvh&&) noexcept;
  ~BrickBvh();

  // Which segments' geometries take part in traversal (one flag per segment id; ids past the end
  // and segments without bricks are ignored). Not thread-safe against collect().
  void setVisible(const std::vector<char>& visible);

  // Clears `hits`, then collects every visible brick whose box the ray org + t dir crosses for t
  // in [tnear, tfar], clipped to that range, merged by cell. Boxes are widened by kBoxMargin so
  // that float rounding never loses a sample at a brick's face. Order unspecified. Thread-safe.
  void collect(const std::array<float, 3>& org, const std::array<float, 3>& dir, float tnear, float tfar,
               RayHits& hits) const;

  static constexpr float kBoxMargin = 1e-3f;  // voxels

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace topovol
