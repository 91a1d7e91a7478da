// Laying out and drawing the tree widget, and its selection by clicks.
#include "ui/tree_panel.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include <imgui.h>

namespace topovol {

void TreePanel::layout(const Tree& tree, const Segmentation& segmentation, std::array<double, 2> valueRange) {
  const auto& segments = segmentation.segments;
  const auto& nodes = tree.nodes;
  nodeAt_.assign(nodes.size(), {-1, -1});
  if (segments.empty() || segments.size() > kMostDrawn) return;
  std::vector<std::vector<uint32_t>> arcsOf(nodes.size());
  for (uint32_t s = 0; s < segments.size(); ++s) {
    arcsOf[segments[s].lowerNode].push_back(s);
    arcsOf[segments[s].upperNode].push_back(s);
  }
  int32_t root = segments[0].lowerNode;
  for (const Segment& s : segments)
    if (nodes[s.lowerNode].rank < nodes[root].rank) root = s.lowerNode;
  // Iterative depth-first search from the lowest node: leaves get consecutive x, inner nodes the
  // mean of their children's.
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
    nodeAt_[done][0] = children[done] ? float(sum[done] / children[done]) : float(leaves++);
    if (!stack.empty()) {
      sum[stack.back().first] += nodeAt_[done][0];
      ++children[stack.back().first];
    }
  }
  const double span = std::max(valueRange[1] - valueRange[0], 1e-300);
  for (size_t n = 0; n < nodes.size(); ++n)
    if (seen[n])
      nodeAt_[n] = {leaves > 1 ? nodeAt_[n][0] / float(leaves - 1) : 0.5f,
                    float((nodes[n].value - valueRange[0]) / span)};
}

std::optional<TreeClick> TreePanel::draw(const Tree& tree, const Segmentation& segmentation,
                                         const std::vector<uint32_t>& selection) const {
  const auto& segments = segmentation.segments;
  if (segments.size() > kMostDrawn || nodeAt_.size() != tree.nodes.size()) {
    ImGui::TextWrapped("%zu segments: too many to draw; raise the threshold.", segments.size());
    return std::nullopt;
  }
  const ImVec2 o = ImGui::GetCursorScreenPos(), size(std::max(ImGui::GetContentRegionAvail().x, 100.0f), 220);
  corner_ = {o.x, o.y};
  size_ = {size.x, size.y};
  ImGui::InvisibleButton("##tree", size);
  const bool hovered = ImGui::IsItemHovered(), clicked = ImGui::IsItemClicked();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  auto at = [&](int32_t node) {
    const std::array<float, 2> p = screenAt(node);
    return ImVec2(p[0], p[1]);
  };
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int64_t nearest = -1;
  float best = 25;  // squared pixels
  for (uint32_t s = 0; hovered && s < segments.size(); ++s) {
    const ImVec2 a = at(segments[s].lowerNode), b = at(segments[s].upperNode);
    const float dx = b.x - a.x, dy = b.y - a.y, len = dx * dx + dy * dy;
    const float t = len > 0 ? std::clamp(((mouse.x - a.x) * dx + (mouse.y - a.y) * dy) / len, 0.0f, 1.0f) : 0;
    const float ex = a.x + t * dx - mouse.x, ey = a.y + t * dy - mouse.y;
    if (ex * ex + ey * ey < best) best = ex * ex + ey * ey, nearest = s;
  }
  std::vector<char> picked(segments.size(), 0);
  for (uint32_t id : selection)
    if (id < picked.size()) picked[id] = 1;
  for (uint32_t s = 0; s < segments.size(); ++s) {
    const ImU32 colour = picked[s]      ? IM_COL32(255, 200, 60, 255)
                         : s == nearest ? IM_COL32(255, 255, 255, 255)
                                        : IM_COL32(140, 150, 170, 255);
    draw->AddLine(at(segments[s].lowerNode), at(segments[s].upperNode), colour,
                  picked[s] || s == nearest ? 3.0f : 1.5f);
  }
  for (const Segment& s : segments)
    for (int32_t n : {s.lowerNode, s.upperNode}) {
      draw->AddCircleFilled(at(n), 3, IM_COL32(200, 210, 230, 255));
      if (segments.size() <= kMostLabelled) {  // type and value, as in the simplified tree
        const NodeType type = n == s.lowerNode ? s.lowerType : s.upperType;
        char label[64];
        std::snprintf(label, sizeof label, "%s %g", std::string(nodeTypeName(type)).c_str(), tree.nodes[n].value);
        draw->AddText(ImVec2(at(n).x + 5, at(n).y - 7), IM_COL32(170, 180, 200, 255), label);
      }
    }
  if (nearest < 0) return std::nullopt;
  const Segment& s = segments[nearest];
  ImGui::SetTooltip("segment %lld: %lld voxels, values %g .. %g", (long long)nearest, (long long)s.stats.voxelCount,
                    s.stats.valueMin, s.stats.valueMax);
  if (!clicked) return std::nullopt;
  return TreeClick{uint32_t(nearest), ImGui::GetIO().KeyCtrl};
}

std::array<float, 2> TreePanel::screenAt(int32_t node) const {  // room on the right for labels
  return {corner_[0] + 8 + nodeAt_[node][0] * (size_[0] - 80),
          corner_[1] + 8 + (1 - nodeAt_[node][1]) * (size_[1] - 16)};
}

std::optional<std::array<float, 2>> TreePanel::arcMiddle(const Segment& segment) const {
  if (size_[0] == 0 || size_t(std::max(segment.lowerNode, segment.upperNode)) >= nodeAt_.size() ||
      nodeAt_[segment.lowerNode][0] < 0)
    return std::nullopt;
  const std::array<float, 2> a = screenAt(segment.lowerNode), b = screenAt(segment.upperNode);
  return std::array<float, 2>{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2};
}

}  // namespace topovol
