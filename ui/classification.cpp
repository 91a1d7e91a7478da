// Carrying a classification by voxel overlap (topology's classOverlap).
#include "ui/classification.h"

#include <algorithm>

namespace topovol {

namespace {

// A segment's class: its group's code, whether hidden, whether selected, in one number.
constexpr uint32_t kHiddenBit = 1, kSelectedBit = 2, kFlags = 4;

std::vector<uint32_t> classesOf(const Classification& c) {
  const size_t count = c.on->segments.size();
  std::vector<uint32_t> classes(count, 0);
  for (size_t g = 0; g < c.groups.size(); ++g)
    for (uint32_t id : c.groups[g].segments)
      if (id < count) classes[id] = GroupId::group(g).code() * kFlags;
  for (uint32_t id : c.hidden)
    if (id < count) classes[id] |= kHiddenBit;
  for (uint32_t id : c.selection)
    if (id < count) classes[id] |= kSelectedBit;
  return classes;
}

}  // namespace

std::string CarryReport::text() const {
  std::string out;
  if (undecided)
    out = std::to_string(undecided) + " segment" + (undecided == 1 ? "" : "s") +
          " had no group holding most of their voxels (now in none)";
  for (const std::string& name : lostGroups)
    out += (out.empty() ? "" : "; ") + ("group '" + name + "' lost its segments");
  return out;
}

Classification carry(const Classification& from, std::shared_ptr<const Segmentation> to, CarryReport* report) {
  if (report) *report = {};
  if (!from.on || to == from.on) return from;
  Classification out = from;
  out.on = to;
  out.hidden.clear();
  out.selection.clear();
  for (SegmentGroup& g : out.groups) g.segments.clear();

  const uint32_t groupCodes = uint32_t(from.groups.size()) + 1, classCount = groupCodes * kFlags;
  const std::vector<int64_t> counts = classOverlap(*from.on, classesOf(from), classCount, *to);
  for (uint32_t t = 0; t < to->segments.size(); ++t) {
    const int64_t* row = &counts[size_t(t) * classCount];
    std::vector<int64_t> inGroup(groupCodes, 0);
    int64_t total = 0, hidden = 0, selected = 0;
    for (uint32_t c = 0; c < classCount; ++c) {
      inGroup[c / kFlags] += row[c];
      total += row[c];
      if (c & kHiddenBit) hidden += row[c];
      if (c & kSelectedBit) selected += row[c];
    }
    const auto most = std::max_element(inGroup.begin(), inGroup.end());
    const double limit = kCarryFraction * double(total);
    if (double(*most) > limit && most != inGroup.begin())
      out.groups[size_t(most - inGroup.begin()) - 1].segments.push_back(t);
    else if (double(*most) <= limit && report)
      ++report->undecided;
    if (double(hidden) > limit) out.hidden.push_back(t);
    if (double(selected) > limit) out.selection.push_back(t);
  }
  if (report)
    for (size_t g = 0; g < from.groups.size(); ++g)
      if (!from.groups[g].segments.empty() && out.groups[g].segments.empty())
        report->lostGroups.push_back(from.groups[g].name);
  return out;
}

}  // namespace topovol
