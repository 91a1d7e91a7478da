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

// Where each node goes, in [0, 1] (x: depth-first from the lowest node, leaves at consecutive
// places and inner nodes at the mean of their children's; y: its value; -1 where not reached),
// and the subtrees bundled at one place because their leaves would not fit `places` apart.
struct Placement {
  std::vector<std::array<float, 2>> at;
  std::vector<LeafBundle> bundles;
  std::vector<int32_t> bundleOf;  // by node: the bundle it lies in below the bundle's root, or -1
};

Placement placeNodes(const Tree& tree, const Segmentation& segmentation,
                     const std::vector<std::vector<uint32_t>>& arcsOf, std::array<double, 2> valueRange,
                     int64_t places) {
  const auto& segments = segmentation.segments;
  const size_t n = tree.nodes.size();
  int32_t root = segments[0].lowerNode;
  for (const Segment& s : segments)
    if (tree.nodes[s.lowerNode].rank < tree.nodes[root].rank) root = s.lowerNode;
  // Depth-first pre-order from the root, each node's parent and the arc to it.
  std::vector<int32_t> order, parent(n, -1);
  std::vector<int64_t> parentArc(n, -1);
  std::vector<char> seen(n, 0);
  std::vector<std::pair<int32_t, size_t>> stack{{root, 0}};
  seen[root] = 1;
  order.push_back(root);
  while (!stack.empty()) {
    auto& [node, next] = stack.back();
    if (next == arcsOf[node].size()) {
      stack.pop_back();
      continue;
    }
    const uint32_t arc = arcsOf[node][next++];
    const int32_t other = segments[arc].lowerNode == node ? segments[arc].upperNode : segments[arc].lowerNode;
    if (seen[other]) continue;
    seen[other] = 1;
    parent[other] = node;
    parentArc[other] = arc;
    order.push_back(other);
    stack.push_back({other, 0});
  }
  // Per node, its subtree's leaves and voxels (with the arc to its parent).
  std::vector<int64_t> leaves(n, 0), voxels(n, 0);
  for (size_t i = order.size(); i-- > 0;) {
    const int32_t v = order[i];
    if (leaves[v] == 0) leaves[v] = 1;
    if (parentArc[v] >= 0) voxels[v] += segments[size_t(parentArc[v])].stats.voxelCount;
    if (parent[v] >= 0) leaves[parent[v]] += leaves[v], voxels[parent[v]] += voxels[v];
  }
  // Bundling every subtree of fewer than `tau` voxels (with two leaves or more) under one that has
  // as many: the places left. The smallest tau that leaves no more than `places` bundles the least.
  auto bundled = [&](int32_t v, int64_t tau) {
    return v != root && leaves[v] >= 2 && voxels[v] < tau && (parent[v] == root || voxels[parent[v]] >= tau);
  };
  auto placesLeft = [&](int64_t tau) {
    int64_t left = leaves[root];
    for (int32_t v : order)
      if (bundled(v, tau)) left -= leaves[v] - 1;
    return left;
  };
  std::vector<int64_t> taus{0};
  for (int32_t v : order)
    if (v != root && leaves[v] >= 2) taus.push_back(voxels[v] + 1);
  std::sort(taus.begin(), taus.end());
  taus.erase(std::unique(taus.begin(), taus.end()), taus.end());
  size_t lo = 0, hi = taus.size() - 1;  // placesLeft falls as tau grows
  while (lo < hi) {
    const size_t mid = (lo + hi) / 2;
    if (placesLeft(taus[mid]) <= places)
      hi = mid;
    else
      lo = mid + 1;
  }
  const int64_t tau = taus[lo];

  Placement out;
  out.at.assign(n, {-1, -1});
  out.bundleOf.assign(n, -1);
  std::vector<int32_t> placeOf(n, -1);  // a bundle's root: its bundle
  int place = 0;
  for (int32_t v : order) {
    const int32_t up =
        parent[v] >= 0 ? (out.bundleOf[parent[v]] >= 0 ? out.bundleOf[parent[v]] : placeOf[parent[v]]) : -1;
    if (up >= 0) {  // below a bundle's root
      out.bundleOf[v] = up;
      out.bundles[size_t(up)].segments.push_back(uint32_t(parentArc[v]));
      out.at[v][0] = out.at[out.bundles[size_t(up)].root][0];
    } else if (bundled(v, tau)) {
      placeOf[v] = int32_t(out.bundles.size());
      out.bundles.push_back({v, leaves[v], {}});
      out.at[v][0] = float(place++);
    } else if (leaves[v] == 1 && v != root) {
      out.at[v][0] = float(place++);
    }
  }
  for (size_t i = order.size(); i-- > 0;) {  // inner nodes at the mean of their children
    const int32_t v = order[i];
    if (out.at[v][0] >= 0) continue;
    double sum = 0;
    int children = 0;
    for (uint32_t arc : arcsOf[v]) {
      const int32_t c = segments[arc].lowerNode == v ? segments[arc].upperNode : segments[arc].lowerNode;
      if (parent[c] == v) sum += out.at[c][0], ++children;
    }
    out.at[v][0] = children ? float(sum / children) : 0;
  }
  const double span = std::max(valueRange[1] - valueRange[0], 1e-300);
  for (size_t v = 0; v < n; ++v)
    if (seen[v])
      out.at[v] = {place > 1 ? out.at[v][0] / float(place - 1) : 0.5f,
                   float((tree.nodes[v].value - valueRange[0]) / span)};
  return out;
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
  const float width = std::max(size[0] - 2 * kMargin, 1.0f), height = std::max(size[1] - 2 * kMargin, 1.0f);
  Placement placed =
      placeNodes(tree, segmentation, arcsOf, valueRange, std::max<int64_t>(2, int64_t(width / kLeafSpacing) + 1));
  const std::vector<std::array<float, 2>>& unit = placed.at;
  for (size_t n = 0; n < unit.size(); ++n)
    if (unit[n][0] >= 0) out.nodeAt[n] = {kMargin + unit[n][0] * width, kMargin + (1 - unit[n][1]) * height};
  out.bundles = std::move(placed.bundles);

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
  auto place = [&](std::string label, const std::array<float, 2>& at, LabelBox::Of of, int32_t owner,
                   const std::vector<uint32_t>& own,
                   const std::vector<std::array<float, 4>>& offsets) {
    const float w = text.charWidth * float(label.size()), h = text.lineHeight;
    for (const auto& [fw, px, fh, py] : offsets) {
      LabelBox box{{at[0] + fw * w + px, at[1] + fh * h + py}, {}, label, of, owner};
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
  // A bundle's count first, beside the end of its stack farthest from its root.
  std::vector<char> inBundle(segments.size(), 0);
  for (size_t b = 0; b < out.bundles.size(); ++b) {
    const LeafBundle& bundle = out.bundles[b];
    int32_t end = bundle.root;
    for (uint32_t arc : bundle.segments) {
      inBundle[arc] = 1;
      for (int32_t node : {segments[arc].lowerNode, segments[arc].upperNode})
        if (std::abs(out.nodeAt[node][1] - out.nodeAt[bundle.root][1]) >
            std::abs(out.nodeAt[end][1] - out.nodeAt[bundle.root][1]))
          end = node;
    }
    std::vector<uint32_t> own = bundle.segments;
    own.insert(own.end(), arcsOf[bundle.root].begin(), arcsOf[bundle.root].end());
    place(std::to_string(bundle.leaves) + " leaves", out.nodeAt[end], LabelBox::Of::Bundle, int32_t(b), own,
          besideNode);
  }
  std::vector<uint32_t> order(segments.size());
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(),
                   [&](uint32_t a, uint32_t b) { return segments[a].stats.voxelCount > segments[b].stats.voxelCount; });
  std::vector<char> labelled(tree.nodes.size(), 0);
  for (uint32_t s : order) {
    if (inBundle[s]) continue;  // its bundle's count stands for it
    const Segment& seg = segments[s];
    const auto &a = out.nodeAt[seg.lowerNode], &b = out.nodeAt[seg.upperNode];
    place(std::to_string(s), {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2}, LabelBox::Of::Arc, int32_t(s), {s}, besideArc);
    for (const auto& [node, type] :
         {std::pair{seg.upperNode, seg.upperType}, std::pair{seg.lowerNode, seg.lowerType}}) {
      if (labelled[node] || placed.bundleOf[node] >= 0) continue;
      labelled[node] = 1;
      char label[64];
      std::snprintf(label, sizeof label, "%s %g", std::string(nodeTypeName(type)).c_str(), tree.nodes[node].value);
      place(label, out.nodeAt[node], LabelBox::Of::Node, node, arcsOf[node], besideNode);
    }
  }
  return out;
}

}  // namespace topovol
