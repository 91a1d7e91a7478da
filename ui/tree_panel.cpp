// Laying out and drawing the tree widget, and its selection by clicks.
#include "ui/tree_panel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <imgui.h>

#include "render/scene/scene.h"

namespace topovol {

void TreePanel::layout(std::array<double, 2> valueRange) {
  valueRange_ = valueRange;
  stale_ = true;
}

// Zoom about the mouse with the wheel (the diagram point under it stays put), pan with a drag,
// back to the whole tree with a double-click; the diagram always covers the widget.
void TreePanel::moveView(const ImGuiIO& io, bool hovered, bool dragging) {
  const std::array<float, 2> mouse{io.MousePos.x - widget_[0], io.MousePos.y - widget_[1]};
  if (hovered && io.MouseWheel != 0) {
    const float before = zoom_;
    zoom_ = std::clamp(zoom_ * std::pow(1.25f, io.MouseWheel), 1.0f, kMostZoom);
    for (int a = 0; a < 2; ++a) pan_[a] = mouse[a] - (mouse[a] - pan_[a]) * zoom_ / before;
  }
  if (dragging) pan_[0] += io.MouseDelta.x, pan_[1] += io.MouseDelta.y;
  if (hovered && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left)) zoom_ = 1, pan_ = {0, 0};
  for (int a = 0; a < 2; ++a) pan_[a] = std::clamp(pan_[a], size_[a] * (1 - zoom_), 0.0f);
}

std::optional<TreeClick> TreePanel::draw(const Tree& tree, const Segmentation& segmentation,
                                         const std::vector<uint32_t>& selection,
                                         const std::vector<std::array<float, 4>>& colours) {
  const auto& segments = segmentation.segments;
  if (segments.size() > kMostDrawn) {
    ImGui::TextWrapped("%zu segments: too many to draw; raise the threshold.", segments.size());
    return std::nullopt;
  }
  // The rest of the panel, less a line for the note and one for the buttons.
  const float below = ImGui::GetTextLineHeightWithSpacing() + ImGui::GetFrameHeightWithSpacing();
  const ImVec2 o = ImGui::GetCursorScreenPos(), size(std::max(ImGui::GetContentRegionAvail().x, 100.0f),
                                                     std::max(ImGui::GetContentRegionAvail().y - below, 120.0f));
  if (size_[0] != size.x || size_[1] != size.y) stale_ = true;
  widget_ = {o.x, o.y};
  size_ = {size.x, size.y};
  ImGui::InvisibleButton("##tree", size);
  const ImGuiIO& io = ImGui::GetIO();
  const bool hovered = ImGui::IsItemHovered();
  moveView(io, hovered, ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left));
  if (stale_ || laidOutZoom_ != zoom_ || layout_.nodeAt.size() != tree.nodes.size()) {
    layout_ = layoutTree(tree, segmentation, valueRange_, {size.x * zoom_, size.y * zoom_},
                         {ImGui::CalcTextSize("0").x, ImGui::GetTextLineHeight()}, kMostDrawn);
    stale_ = false;
    laidOutZoom_ = zoom_;
  }
  // A click: released where it was pressed (a drag pans).
  const float threshold = io.MouseDragThreshold;
  const bool clicked = hovered && ImGui::IsMouseReleased(ImGuiMouseButton_Left) &&
                       io.MouseDragMaxDistanceSqr[0] < threshold * threshold;
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->PushClipRect(o, ImVec2(o.x + size.x, o.y + size.y), true);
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
  const std::array<float, 2> corner{widget_[0] + pan_[0], widget_[1] + pan_[1]};
  for (const LabelBox& label : layout_.labels)
    draw->AddText(ImVec2(corner[0] + label.lo[0], corner[1] + label.lo[1]),
                  label.of == LabelBox::Of::Node ? IM_COL32(170, 180, 200, 255) : IM_COL32(230, 200, 120, 255),
                  label.text.c_str());
  draw->PopClipRect();
  if (zoom_ > 1)
    ImGui::TextDisabled("zoom %.1fx (double-click: 1x); %lld labels left out", zoom_,
                        (long long)layout_.labelsLeftOut);
  else if (layout_.labelsLeftOut > 0)
    ImGui::TextDisabled("%lld labels left out: the wheel zooms in", (long long)layout_.labelsLeftOut);
  if (nearest < 0) return std::nullopt;
  const Segment& s = segments[nearest];
  ImGui::SetTooltip("segment %lld: %lld voxels, values %g .. %g", (long long)nearest, (long long)s.stats.voxelCount,
                    s.stats.valueMin, s.stats.valueMax);
  if (!clicked) return std::nullopt;
  return TreeClick{uint32_t(nearest), ImGui::GetIO().KeyCtrl};
}

std::array<float, 2> TreePanel::screenAt(int32_t node) const {
  return {widget_[0] + pan_[0] + layout_.nodeAt[node][0], widget_[1] + pan_[1] + layout_.nodeAt[node][1]};
}

std::optional<std::array<float, 2>> TreePanel::arcMiddle(const Segment& segment) const {
  if (size_[0] == 0 || size_t(std::max(segment.lowerNode, segment.upperNode)) >= layout_.nodeAt.size() ||
      layout_.nodeAt[segment.lowerNode][0] < 0)
    return std::nullopt;
  const std::array<float, 2> a = screenAt(segment.lowerNode), b = screenAt(segment.upperNode);
  const std::array<float, 2> m{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2};
  for (int i = 0; i < 2; ++i)
    if (!(m[i] >= widget_[i] && m[i] <= widget_[i] + size_[i])) return std::nullopt;
  return m;
}

}  // namespace topovol
