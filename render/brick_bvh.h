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
class RayHits {
 public:
  std::vector<CellHit> cells;

  void clear() {
    cells.clear();
    if (++generation_ == 0) stamp_.fill(0), generation_ = 1;  // after 2^32 rays
  }
  // Adds [enter, exit) to the cell's interval.
  void add(uint32_t cell, float enter, float exit);
  bool contains(uint32_t cell);

 private:
  // The cell's hit, or null; then freeSlot is where the hash can take it (kSlots: it cannot).
  CellHit* find(uint32_t cell, uint32_t& freeSlot);
  // A small hash from cell to its index in `cells`; entries of earlier rays have older stamps.
  static constexpr uint32_t kSlots = 256;
  std::array<uint32_t, kSlots> key_{}, index_{}, stamp_{};
  uint32_t generation_ = 1;
};

constexpr int kPacketSize = 8;  // rays traced together (Embree's 8-wide packets)

// Up to kPacketSize rays to collect together; inactive lanes are skipped.
struct RayPacket {
  std::array<std::array<float, 3>, kPacketSize> org{}, dir{};
  std::array<float, kPacketSize> tnear{}, tfar{};
  std::array<bool, kPacketSize> active{};
};

// What Embree is given for one brick: a ray that crosses `hit` collects the brick's cell, with the
// ray's interval inside `span` (merged with what the cell's other bricks add).
struct BrickBounds {
  Box3 hit;   // empty: the brick can add nothing (its transfer function is transparent there) and is left out
  Box3 span;  // the hit box itself, or the whole cell where the marcher must sample all of it
};

class BrickBvh {
 public:
  // One geometry per segment, of its bricks' hit boxes (bounds: one per brick of the pool; copied).
  // All segments start visible.
  BrickBvh(const BrickPool& pool, const std::vector<BrickBounds>& bounds);
  BrickBvh(BrickBvh&&) noexcept;
  BrickBvh& operator=(BrickBvh&&) noexcept;
  ~BrickBvh();

  // Which segments' geometries take part in traversal (one flag per segment id; ids past the end
  // and segments without bricks are ignored). Not thread-safe against collect().
  void setVisible(const std::vector<char>& visible);

  // For each active ray of the packet, clears hits[i], then collects every visible brick whose hit
  // box the ray org + t dir crosses for t in [tnear, tfar]: its span box's interval, clipped to that
  // range, merged by cell.
  // Boxes are widened by kBoxMargin so that float rounding never loses a sample at a brick's face.
  // Order unspecified; the same hits as tracing the ray alone. Thread-safe.
  void collect(const RayPacket& packet, RayHits* hits) const;

  static constexpr float kBoxMargin = 1e-3f;  // voxels

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace topovol
