// Embree's part: one user geometry per segment, made of the boxes of the segment's bricks, so a ray
// finds every brick it crosses in one traversal and the marcher samples only inside them. Showing
// or hiding a segment enables or disables its geometry; nothing is rebuilt.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/grids/brick_pool.h"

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

  void clear() { cells.clear(), seen_ = 0; }
  // Adds [enter, exit) to the cell's interval.
  void add(uint32_t cell, float enter, float exit);
  bool contains(uint32_t cell) const { return find(cell) != nullptr; }

 private:
  // A chunk of a ray crosses a few dozen cells at most (about 30 with kChunkVoxels = 64), each of
  // whose bricks asks: a one-word filter answers most new cells, a slot per cell % 64 most known
  // ones, a search the rest. Clearing costs one word.
  const CellHit* find(uint32_t cell) const {
    const unsigned h = cell % kSlots;
    if (!(seen_ >> h & 1)) return nullptr;
    if (cells[slot_[h]].cell == cell) return &cells[slot_[h]];
    for (size_t i = cells.size(); i-- > 0;)
      if (cells[i].cell == cell) return &cells[i];
    return nullptr;
  }
  static constexpr unsigned kSlots = 64;
  uint64_t seen_ = 0;                   // bit h: some cell c with c % kSlots = h is in `cells`
  std::array<uint8_t, kSlots> slot_{};  // where the latest such cell is in `cells` (when it fits)
};

constexpr int kPacketSize = 8;  // rays traced together (Embree's 8-wide packets)

// Up to kPacketSize rays to collect together; inactive lanes are skipped.
struct RayPacket {
  std::array<std::array<float, 3>, kPacketSize> org{}, dir{};
  std::array<float, kPacketSize> tnear{}, tfar{};
  std::array<bool, kPacketSize> active{};
};

// What Embree is given: per brick of the pool, the box a ray must cross to collect the brick's
// cell (empty: the brick can add nothing, as its transfer function is transparent there, and is
// left out), and per cell the box whose ray interval the marcher then samples. The first brick of
// a cell a ray crosses records the cell; the others cost a lookup.
struct BrickBounds {
  std::vector<Box3> hit;       // by brick
  std::vector<Box3> cellSpan;  // by cell
};

class BrickBvh {
 public:
  // One geometry per segment, of its bricks' hit boxes (copied). All segments start visible.
  BrickBvh(const BrickPool& pool, const BrickBounds& bounds);
  BrickBvh(BrickBvh&&) noexcept;
  BrickBvh& operator=(BrickBvh&&) noexcept;
  ~BrickBvh();

  // Which segments' geometries take part in traversal (one flag per segment id; ids past the end
  // and segments without bricks are ignored). Not thread-safe against collect().
  void setVisible(const std::vector<char>& visible);

  // For each active ray of the packet, clears hits[i], then collects the cell of every visible
  // brick whose hit box the ray org + t dir crosses for t in [tnear, tfar], with the interval of
  // the cell's span within that range.
  // Boxes are widened by kBoxMargin so that float rounding never loses a sample at a brick's face.
  // Order unspecified; the same hits as tracing the ray alone. Thread-safe.
  void collect(const RayPacket& packet, RayHits* hits) const;

  static constexpr float kBoxMargin = 1e-3f;  // voxels

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace topovol
