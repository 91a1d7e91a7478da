// The part of a volume a scene shows, as two sparse OpenVDB grids: `value` (float) and `segment`
// (int32 segment ids), both active exactly at the voxels of shown segments; the value grid also
// keeps the leaves around them that trilinear interpolation (and gradients) at a segment's border
// read. Hidden segments' voxels are inactive, and leaves with nothing shown are absent.
//
// Why not one float grid per segment: each OpenVDB grid carries its own internal nodes (about
// 270 KB for the standard 5-4-3 tree) and each segment touching a leaf duplicates its 2 KB of
// values, gigabytes for a finely segmented scan (the README's "Bricks" gives the figures).
// OpenVDB stays inside segment_volume.cpp.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "render/grids/brick_pool.h"
#include "topology/input/input.h"
#include "topology/topology.h"

namespace topovol {

struct GridInfo {
  int64_t activeVoxels = 0;
  int64_t leaves = 0;  // with or without active voxels
  int64_t bytes = 0;   // OpenVDB's own memUsage()
};

class SegmentVolume {
 public:
  // The voxels of segments s with shown[s] (one flag per segment), from the per-voxel ids of
  // `segmentation`. `border`: see BrickPool::border. Values are stored as float; a float64 volume
  // with values beyond float's range is refused (InputError). Runs in parallel; the result does not depend on the
  // thread count. `reach`: also a (segment-less) leaf of the segment grid, and so of the pool, wherever a shown voxel
  // is within the border of it: the exact boundary rule lets a shown segment reach a voxel beyond its own voxels;
  // and in each 8^3 region of the volume (x fastest) flagged in `reachLeaves` (if given), where it can reach
  // between other segments' voxels (leavesReaching).
  SegmentVolume(const Volume& volume, const Segmentation& segmentation, const std::vector<char>& shown, int border,
                bool reach = false, const std::vector<char>& reachLeaves = {});
  SegmentVolume(SegmentVolume&&) noexcept;
  SegmentVolume& operator=(SegmentVolume&&) noexcept;
  ~SegmentVolume();

  GridInfo valueGrid() const;
  GridInfo segmentGrid() const;

  // The leaves and bricks of the shown voxels (see BrickPool), their blocks' values read from
  // `volume`, the one given to the constructor (the value grid holds only the leaves near shown voxels).
  BrickPool bricks(const Volume& volume) const;

  struct Impl;  // the grids themselves: render/grids/segment_volume_grids.h
  const Impl& grids() const;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace topovol
