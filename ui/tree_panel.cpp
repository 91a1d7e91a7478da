// Laying out and drawing the tree widget, and its selection by clicks.
#include "ui/tree_panel.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include <imgui.h>

#include "render/scene/scene.h"

namespace topovol {

void TreePanel::layout(std::array<double, 2> valueRange) {
  valueRange_ = valueRange;
  stale_ = true;
}

std::optional<TreeClick> TreePanel::draw(const Tree& tree, const Segmentation& segmentation,
                                         const std::vector<uint32_t>& selection,
                                         const std::vector<std::array<float, 4>>& colours) const {
  const auto& segments = segmentation.segments;
  if (segments.size() > kMostDrawn) {
    ImGui::TextWrapped("%zu segments: too many to draw; raise the threshold.", segments.size());
    return std::nullopt;
  }
  // The rest of the panel, less two lines for the buttons and the labels' note.
  const float line = ImGui::GetTextLineHeightWithSpacing();
  const ImVec2 o = ImGui::GetCursorScreenPos(), size(std::max(ImGui::GetContentRegionAvail().x, 100.0f),
                                                     std::max(ImGui::GetContentRegionAvail().y - 2 * line, 120.0f));
  if (stale_ || size_[0] != size.x || size_[1] != size.y || layout_.nodeAt.size() != tree.nodes.size()) {
    layout_ = layoutTree(tree, segmentation, valueRange_, {size.x, size.y},
                         {ImGui::CalcTextSize("0").x, ImGui::GetTextLineHeight()}, kMostDrawn);
    stale_ = false;
  }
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
    const std::array<float, 4> c = s < colours.size() ? colours[s] : std::array<float, 4>{0.6f, 0.6f, 0.7f, 1};
    const ImU32 colour = picked[s]      ? IM_COL32(255, 200, 60, 255)
                         : s == nearest ? IM_COL32(255, 255, 255, 255)
                                        : ImGui::ColorConvertFloat4ToU32(ImVec4(linearToSrgb(c[0]), linearToSrgb(c[1]),
                                                                                linearToSrgb(c[2]), c[3]));
    draw->AddLine(at(segments[s].lowerNode), at(segments[s].upperNode), colour,
                  picked[s] || s == nearest ? 3.0f : 2.0f);
  }
  for (const Segment& s : segments)
    for (int32_t n : {s.lowerNode, s.upperNode}) draw->AddCircleFilled(at(n), 3, IM_COL32(200, 210, 230, 255));
  for (const LabelBox& label : layout_.labels)
    draw->AddText(ImVec2(corner_[0] + label.lo[0], corner_[1] + label.lo[1]),
                  label.ofArc ? IM_COL32(230, 200, 120, 255) : IM_COL32(170, 180, 200, 255), label.text.c_str());
  if (layout_.labelsLeftOut > 0)
    ImGui::TextDisabled("%lld labels left out (no room without overlap)", (long long)layout_.labelsLeftOut);
  if (nearest < 0) return std::nullopt;
  const Segment& s = segments[nearest];
  ImGui::SetTooltip("segment %lld: %lld voxels, values %g .. %g", (long long)nearest, (long long)s.stats.voxelCount,
                    s.stats.valueMin, s.stats.valueMax);
  if (!clicked) return std::nullopt;
  return TreeClick{uint32_t(nearest), ImGui::GetIO().KeyCtrl};
}

std::array<float, 2> TreePanel::screenAt(int32_t node) const {
  return {corner_[0] + layout_.nodeAt[node][0], corner_[1] + layout_.nodeAt[node][1]};
}

std::optional<std::array<float, 2>> TreePanel::arcMiddle(const Segment& segment) const {
  if (size_[0] == 0 || size_t(std::max(segment.lowerNode, segment.upperNode)) >= layout_.nodeAt.size() ||
      layout_.nodeAt[segment.lowerNode][0] < 0)
    return std::nullopt;
  const std::array<float, 2> a = screenAt(segment.lowerNode), b = screenAt(segment.upperNode);
  return std::array<float, 2>{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2};
}

}  // namespace topovol
