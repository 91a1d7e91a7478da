// Placing the tree widget's nodes, and its labels where they overlap nothing.
#include "ui/tree_layout.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace topovol {

namespace {

constexpr float kMargin = 8;  // pixels between the diagram and the widget's border
constexpr float kBin = 32;    // the side of the bins that find what a label could overlap

// Each node's arcs (segment ids).
std::vector<std::vector<uint32_t>> arcsOfNodes(const Tree& tree, const Segmentation& segmentation) {
  std::vector<std::vector<uint32_t>> arcsOf(tree.nodes.size());
  for (uint32_t s = 0; s < segmentation.segments.size(); ++s) {
    arcsOf[segmentation.segments[s].lowerNode].push_back(s);
    arcsOf[segmentation.segments[s].upperNode].push_back(s);
  }
  return arcsOf;
}

// Each node's x (depth-first from the lowest node: leaves at consecutive places, inner nodes at
// the mean of their children's) and y (its value), in [0, 1]; -1 where not reached.
std::vector<std::array<float, 2>> placeNodes(const Tree& tree, const Segmentation& segmentation,
                                             const std::vector<std::vector<uint32_t>>& arcsOf,
                                             std::array<double, 2> valueRange) {
  const auto& segments = segmentation.segments;
  const auto& nodes = tree.nodes;
  std::vector<std::array<float, 2>> at(nodes.size(), {-1, -1});
  int32_t root = segments[0].lowerNode;
  for (const Segment& s : segments)
    if (nodes[s.lowerNode].rank < nodes[root].rank) root = s.lowerNode;
  std::vector<char> seen(nodes.size(), 0);
  std::vector<std::pair<int32_t, size_t>> stack{{root, 0}};
  std::vector<double> sum(nodes.size(), 0);
  std::vector<int> children(nodes.size(), 0);
  int leaves = 0;
  seen[root] = 1;
  while (!stack.empty()) {
    auto& [node, next] = stack.back();
    if (next < arcsOf[node].size()) {
      const Segment& s = segments[arcsOf[node][next++]];
      const int32_t other = s.lowerNode == node ? s.upperNode : s.lowerNode;
      if (!seen[other]) {
        seen[other] = 1;
        stack.push_back({other, 0});
      }
      continue;
    }
    const int32_t done = node;
    stack.pop_back();
    at[done][0] = children[done] ? float(sum[done] / children[done]) : float(leaves++);
    if (!stack.empty()) {
      sum[stack.back().first] += at[done][0];
      ++children[stack.back().first];
    }
  }
  const double span = std::max(valueRange[1] - valueRange[0], 1e-300);
  for (size_t n = 0; n < nodes.size(); ++n)
    if (seen[n])
      at[n] = {leaves > 1 ? at[n][0] / float(leaves - 1) : 0.5f, float((nodes[n].value - valueRange[0]) / span)};
  return at;
}

// Whether the line from a to b crosses the box (Liang-Barsky clipping).
bool crosses(const std::array<float, 2>& a, const std::array<float, 2>& b, const LabelBox& box) {
  float t0 = 0, t1 = 1;
  for (int axis = 0; axis < 2; ++axis) {
    const float d = b[axis] - a[axis];
    for (const auto& [p, q] : {std::pair{-d, a[axis] - box.lo[axis]}, std::pair{d, box.hi[axis] - a[axis]}}) {
      if (p == 0) {
        if (q < 0) return false;
        continue;
      }
      const float t = q / p;
      if (p < 0) t0 = std::max(t0, t);
      if (p > 0) t1 = std::min(t1, t);
    }
  }
  return t0 <= t1;
}

// The placed labels and the arcs, by the bins their boxes cover.
class Occupancy {
 public:
  Occupancy(std::array<float, 2> size)
      : columns_(int(std::ceil(size[0] / kBin)) + 1), bins_(size_t(columns_) * size_t(int(size[1] / kBin) + 2)) {}

  template <class F> void forBins(const std::array<float, 2>& lo, const std::array<float, 2>& hi, F&& f) {
    const int rows = int(bins_.size()) / columns_;
    for (int y = std::clamp(int(lo[1] / kBin), 0, rows - 1); y <= std::clamp(int(hi[1] / kBin), 0, rows - 1); ++y)
      for (int x = std::clamp(int(lo[0] / kBin), 0, columns_ - 1); x <= std::clamp(int(hi[0] / kBin), 0, columns_ - 1);
           ++x)
        f(bins_[size_t(y) * size_t(columns_) + size_t(x)]);
  }
  // Entries: labels as their index, arcs as -1 - segment.
  void add(const std::array<float, 2>& lo, const std::array<float, 2>& hi, int64_t entry) {
    forBins(lo, hi, [&](std::vector<int64_t>& bin) { bin.push_back(entry); });
  }

 private:
  int columns_;
  std::vector<std::vector<int64_t>> bins_;
};

}  // namespace

bool overlap(const LabelBox& a, const LabelBox& b) {
  return a.lo[0] < b.hi[0] && b.lo[0] < a.hi[0] && a.lo[1] < b.hi[1] && b.lo[1] < a.hi[1];
}

TreeLayout layoutTree(const Tree& tree, const Segmentation& segmentation, std::array<double, 2> valueRange,
                      std::array<float, 2> size, TextMetrics text, size_t mostDrawn) {
  TreeLayout out;
  const auto& segments = segmentation.segments;
  out.nodeAt.assign(tree.nodes.size(), {-1, -1});
  if (segments.empty() || segments.size() > mostDrawn) return out;
  const std::vector<std::vector<uint32_t>> arcsOf = arcsOfNodes(tree, segmentation);
  const std::vector<std::array<float, 2>> unit = placeNodes(tree, segmentation, arcsOf, valueRange);
  const float width = std::max(size[0] - 2 * kMargin, 1.0f), height = std::max(size[1] - 2 * kMargin, 1.0f);
  for (size_t n = 0; n < unit.size(); ++n)
    if (unit[n][0] >= 0) out.nodeAt[n] = {kMargin + unit[n][0] * width, kMargin + (1 - unit[n][1]) * height};

  Occupancy occupied(size);
  for (uint32_t s = 0; s < segments.size(); ++s) {
    const auto &a = out.nodeAt[segments[s].lowerNode], &b = out.nodeAt[segments[s].upperNode];
    occupied.add({std::min(a[0], b[0]), std::min(a[1], b[1])}, {std::max(a[0], b[0]), std::max(a[1], b[1])},
                 -1 - int64_t(s));
  }
  // A box fits if it stays in the widget and meets no label and no arc but `own` ones.
  auto fits = [&](const LabelBox& box, const std::vector<uint32_t>& own) {
    if (box.lo[0] < 0 || box.lo[1] < 0 || box.hi[0] > size[0] || box.hi[1] > size[1]) return false;
    bool free = true;
    occupied.forBins(box.lo, box.hi, [&](const std::vector<int64_t>& bin) {
      for (int64_t e = 0; free && e < int64_t(bin.size()); ++e) {
        const int64_t entry = bin[size_t(e)];
        if (entry >= 0) {
          free = !overlap(box, out.labels[size_t(entry)]);
        } else {
          const uint32_t arc = uint32_t(-1 - entry);
          if (std::find(own.begin(), own.end(), arc) != own.end()) continue;
          free = !crosses(out.nodeAt[segments[arc].lowerNode], out.nodeAt[segments[arc].upperNode], box);
        }
      }
    });
    return free;
  };
  // Places `label` at the first offset from `at` that fits (each offset the box's top-left corner
  // relative to `at`, in units of its width and height plus pixels).
  auto place = [&](std::string label, const std::array<float, 2>& at, bool ofArc, int32_t owner,
                   const std::vector<uint32_t>& own,
                   const std::vector<std::array<float, 4>>& offsets) {
    const float w = text.charWidth * float(label.size()), h = text.lineHeight;
    for (const auto& [fw, px, fh, py] : offsets) {
      LabelBox box{{at[0] + fw * w + px, at[1] + fh * h + py}, {}, label, ofArc, owner};
      box.hi = {box.lo[0] + w, box.lo[1] + h};
      if (!fits(box, own)) continue;
      occupied.add(box.lo, box.hi, int64_t(out.labels.size()));
      out.labels.push_back(std::move(box));
      return;
    }
    ++out.labelsLeftOut;
  };
  // Right, left, above and below a node; beside an arc's middle, right or left, then higher or lower.
  const std::vector<std::array<float, 4>> besideNode{{0, 5, -0.5f, 0}, {-1, -5, -0.5f, 0}, {-0.5f, 0, -1, -4},
                                                     {-0.5f, 0, 0, 4}};
  const std::vector<std::array<float, 4>> besideArc{{0, 4, -0.5f, 0}, {-1, -4, -0.5f, 0}, {0, 4, -1.5f, 0},
                                                    {-1, -4, -1.5f, 0}, {0, 4, 0.5f, 0}, {-1, -4, 0.5f, 0}};
  std::vector<uint32_t> order(segments.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return segments[a].stats.voxelCount > segments[b].stats.voxelCount;
  });
  std::vector<char> labelled(tree.nodes.size(), 0);
  for (uint32_t s : order) {
    const Segment& seg = segments[s];
    const auto &a = out.nodeAt[seg.lowerNode], &b = out.nodeAt[seg.upperNode];
    place(std::to_string(s), {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2}, true, int32_t(s), {s}, besideArc);
    for (const auto& [node, type] : {std::pair{seg.upperNode, seg.upperType}, std::pair{seg.lowerNode, seg.lowerType}}) {
      if (labelled[node]) continue;
      labelled[node] = 1;
      char label[64];
      std::snprintf(label, sizeof label, "%s %g", std::string(nodeTypeName(type)).c_str(), tree.nodes[node].value);
      place(label, out.nodeAt[node], false, node, arcsOf[node], besideNode);
    }
  }
  return out;
}

}  // namespace topovol
