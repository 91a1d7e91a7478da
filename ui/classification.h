// What the user made of the segments: their groups (with names and transfer functions), the hidden
// ones and the selection, on the segmentation it was made on. Carried to another tree, mesh or
// threshold by voxel overlap, so that it belongs to features rather than to segment ids.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "render/scene/scene.h"

namespace topovol {

struct Classification {
  std::shared_ptr<const Segmentation> on;  // whose segment ids the lists name
  TransferFunction defaultTransferFunction;
  std::vector<SegmentGroup> groups;
  std::vector<uint32_t> hidden, selection;  // sorted
  GroupId editing;                          // the group the editor had (restored, but not an edit)
  bool operator==(const Classification& o) const {
    return on == o.on && defaultTransferFunction == o.defaultTransferFunction && groups == o.groups &&
           hidden == o.hidden && selection == o.selection;
  }
};

// A new segment joins the group that holds more than this fraction of its voxels, and is hidden
// (selected) when more than this fraction of its voxels were hidden (selected).
inline constexpr double kCarryFraction = 0.5;

// What a carry could not keep.
struct CarryReport {
  size_t undecided = 0;                 // segments no group held more than kCarryFraction of: default
  std::vector<std::string> lostGroups;  // groups that had segments and now have none
  std::string text() const;             // one line for the window, "" if everything was carried
};

// `from` on another segmentation of the same volume (the same one: `from` as it is). Transfer
// functions, names and the edited group stay; the lists are recomputed from the overlap.
Classification carry(const Classification& from, std::shared_ptr<const Segmentation> to, CarryReport* report = nullptr);

}  // namespace topovol
