// Embree's part: one user geometry whose primitives are the leaves with shown bricks, each bounded
// by those bricks' boxes, so a ray finds every leaf it must sample in one traversal, one callback a
// leaf however many of its bricks it crosses. Showing or hiding a segment remakes the primitives
// and rebuilds the hierarchy over them (a few milliseconds on bonsai's 32 k leaves).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "render/grids/segment_volume.h"

namespace topovol {

struct LeafHit {
  float enter = 0, exit = 0;  // the union of the ray intervals inside the leaf's visible bricks
  uint32_t leaf = 0;          // index into BrickPool::leaves
};

// What one ray collects: each leaf once (Embree reports each leaf's primitive once a ray; add()
// merges a repeat all the same). Reused from ray to ray, so collecting allocates nothing.
class RayHits {
 public:
  std::vector<LeafHit> leaves;

  void clear() { leaves.clear(), seen_ = 0; }
  // Adds [enter, exit) to the leaf's interval.
  void add(uint32_t leaf, float enter, float exit);
  bool contains(uint32_t leaf) const { return find(leaf) != nullptr; }

 private:
  // A chunk of a ray crosses a few dozen leaves at most (about 30 with kChunkVoxels = 64): a
  // one-word filter answers most new leaves, a slot per leaf % 64 most known ones, a search the
  // rest. Clearing costs one word.
  const LeafHit* find(uint32_t leaf) const {
    const unsigned h = leaf % kSlots;
    if (!(seen_ >> h & 1)) return nullptr;
    if (leaves[slot_[h]].leaf == leaf) return &leaves[slot_[h]];
    for (size_t i = leaves.size(); i-- > 0;)
      if (leaves[i].leaf == leaf) return &leaves[i];
    return nullptr;
  }
  static constexpr unsigned kSlots = 64;
  uint64_t seen_ = 0;                   // bit h: some leaf c with c % kSlots = h is in `leaves`
  std::array<uint8_t, kSlots> slot_{};  // where the latest such leaf is in `leaves` (when it fits)
};

// The collected leaves' intervals (sorted in place) as sorted, disjoint spans of the ray.
void spansOf(std::vector<LeafHit>& hits, std::vector<std::array<double, 2>>& spans);

constexpr int kPacketSize = 8;  // rays traced together (Embree's 8-wide packets)

// Up to kPacketSize rays to collect together; inactive lanes are skipped.
struct RayPacket {
  std::array<std::array<float, 3>, kPacketSize> org{}, dir{};
  std::array<float, kPacketSize> tnear{}, tfar{};
  std::array<bool, kPacketSize> active{};
};

// What Embree is given: per brick of the pool, the box a ray must cross to collect the brick's
// leaf (empty: the brick can add nothing, as its transfer function is transparent there, and is
// left out), and per leaf the box whose ray interval the marcher then samples.
struct BrickBounds {
  std::vector<Box3> hit;       // by brick
  std::vector<Box3> leafSpan;  // by leaf
  // Bricks a ray need not find while others find their leaf for them: brick b's covers are
  // cover[coverStart[b] .. coverStart[b + 1]), bricks of its leaf (themselves without covers)
  // whose hit boxes together hold every point where b can be sampled. b is traversed only while
  // its segment is shown and some cover's is not. Empty: every brick has none.
  std::vector<uint32_t> coverStart, cover;
};

class BrickBvh {
 public:
  // The bricks' hit boxes (copied) grouped by leaf, with their covers' segments. All segments
  // start visible.
  BrickBvh(const BrickPool& pool, const BrickBounds& bounds);
  BrickBvh(BrickBvh&&) noexcept;
  BrickBvh& operator=(BrickBvh&&) noexcept;
  ~BrickBvh();

  // Which segments' bricks take part in traversal (one flag per segment id; ids past the end are
  // hidden), with the covered bricks (BrickBounds::cover) of which some cover is hidden. Rebuilds
  // only if some brick changes. Not thread-safe against collect().
  void setVisible(const std::vector<char>& visible);

  // For each active ray of the packet, clears hits[i], then collects the leaf of every visible
  // brick whose hit box the ray org + t dir crosses for t in [tnear, tfar], with the interval of
  // the leaf's span within that range.
  // Boxes are widened by kBoxMargin so that float rounding never loses a sample at a brick's face.
  // Order unspecified; the same hits as tracing the ray alone. Thread-safe.
  void collect(const RayPacket& packet, RayHits* hits) const;

  static constexpr float kBoxMargin = 1e-3f;  // voxels

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace topovol
