// The transfer-function editor: function choice, colour map, opacity points, histograms.
#include "ui/transfer_function_panel.h"

#include <algorithm>
#include <cmath>

#include <imgui.h>

#include "render/scene/scene.h"

namespace topovol {

namespace {

constexpr float kPickRadius = 6;  // pixels from a point that grab it
constexpr int kColorSlices = 96;  // of the colour strip under the plot

ImU32 screenColor(const Rgba& c, float alpha = 1) {
  return ImGui::ColorConvertFloat4ToU32(
      ImVec4(linearToSrgb(c.rgb[0]), linearToSrgb(c.rgb[1]), linearToSrgb(c.rgb[2]), alpha));
}

std::string groupLabel(const Scene& scene, GroupId g, size_t segmentCount) {
  const size_t n = segmentsOfGroup(scene, g, segmentCount).size();
  const std::string name = g.isDefault()                 ? "default"
                           : groupName(scene, g).empty() ? "group " + std::to_string(g.index())
                                                         : groupName(scene, g);
  return name + " (" + std::to_string(n) + " segments)";
}

}  // namespace

bool TransferFunctionPanel::draw(Scene& scene, GroupId& editing, const View& view) {
  if (!editing.isDefault() && editing.index() >= scene.groups.size()) editing = GroupId();
  bool changed = groupList(scene, editing, view);
  TransferFunction& tf = groupTransferFunction(scene, editing);
  const std::vector<std::string>& maps = colorMapNames();
  const auto current = std::find(maps.begin(), maps.end(), tf.colorMapName);
  if (ImGui::BeginCombo("colour map", current == maps.end() ? "(points)" : current->c_str())) {
    for (const std::string& name : maps)
      if (ImGui::Selectable(name.c_str(), name == tf.colorMapName) && name != tf.colorMapName)
        changed |= setColorMap(tf, name, view.valueRange[0], view.valueRange[1]);
    ImGui::EndCombo();
  }
  // Scenes' opacities per voxel are often 0.01-0.1: the axis can zoom in on them.
  static constexpr float kTops[] = {1, 0.5f, 0.2f, 0.1f, 0.05f, 0.02f};
  if (ImGui::BeginCombo("opacity axis", ("0 .. " + std::to_string(axisTop).substr(0, 4)).c_str())) {
    for (float top : kTops)
      if (ImGui::Selectable(("0 .. " + std::to_string(top).substr(0, 4)).c_str(), top == axisTop)) axisTop = top;
    ImGui::EndCombo();
  }
  changed |= editor(tf, view);
  ImGui::TextDisabled("drag a point; click to add, right-click to delete");
  if (scene.render.mode == RenderSettings::Mode::Path) changed |= lightTransport(tf);
  ImGui::TextDisabled("histogram: %s", view.histogramOf.c_str());
  return changed;
}

// What the path tracer reads of the edited function besides opacity and colour.
bool TransferFunctionPanel::lightTransport(TransferFunction& tf) {
  float g = float(tf.g), emission = float(tf.emission);
  bool changed = false;
  if (ImGui::SliderFloat("phase g", &g, -0.99f, 0.99f, "%.2f")) tf.g = g, changed = true;
  if (ImGui::SliderFloat("emission", &emission, 0, 10, "%.2f", ImGuiSliderFlags_Logarithmic))
    tf.emission = emission, changed = true;
  return changed;
}

bool TransferFunctionPanel::groupList(Scene& scene, GroupId& editing, const View& view) {
  bool changed = false;
  if (ImGui::BeginCombo("edit", groupLabel(scene, editing, view.segmentCount).c_str())) {
    for (size_t code = 0; code <= scene.groups.size(); ++code) {
      const GroupId g = code == 0 ? GroupId() : GroupId::group(code - 1);
      if (ImGui::Selectable(groupLabel(scene, g, view.segmentCount).c_str(), g == editing)) editing = g, dragging = -1;
    }
    ImGui::EndCombo();
  }
  if (ImGui::Button("new transfer function")) {
    editing = addGroup(scene, "group " + std::to_string(scene.groups.size()));
    changed = true;
  }
  if (!editing.isDefault()) {
    // The name, taken when the field is left or Enter is pressed (refused if another group has it).
    SegmentGroup& group = scene.groups[editing.index()];
    if (!nameActive_ || nameOf_ != editing) nameBuffer_ = group.name;
    nameBuffer_.resize(64, '\0');
    ImGui::SetNextItemWidth(160);
    ImGui::InputText("name", nameBuffer_.data(), nameBuffer_.size());
    nameActive_ = ImGui::IsItemActive();
    nameOf_ = editing;
    if (ImGui::IsItemDeactivatedAfterEdit()) changed |= renameGroup(scene, editing, nameBuffer_.c_str());
    ImGui::SameLine();
    if (ImGui::Button("delete")) {  // its segments go back to the default
      scene.groups.erase(scene.groups.begin() + std::ptrdiff_t(editing.index()));
      editing = GroupId();
      return true;
    }
  }
  const std::vector<uint32_t>& selection = *view.selection;
  ImGui::BeginDisabled(selection.empty());
  const std::string apply = "apply to the " + std::to_string(selection.size()) + " selected segments";
  if (ImGui::Button(apply.c_str())) {
    assignSegments(scene, editing, selection);
    changed = true;
  }
  ImGui::EndDisabled();
  if (!editing.isDefault() && ImGui::CollapsingHeader("apply to segments")) {
    const std::vector<GroupId> groups = segmentGroups(scene, view.segmentCount);
    for (uint32_t id = 0; id < view.segmentCount && id < 256; ++id) {
      bool in = groups[id] == editing;
      if (ImGui::Checkbox(("segment " + std::to_string(id)).c_str(), &in)) {
        assignSegments(scene, in ? editing : GroupId(), {id});
        changed = true;
      }
    }
  }
  return changed;
}

// The opacity curve over the histogram, with the colour map as a strip below it.
bool TransferFunctionPanel::editor(TransferFunction& tf, const View& view) {
  const ImVec2 o = ImGui::GetCursorScreenPos(), size(std::max(ImGui::GetContentRegionAvail().x, 100.0f), 150);
  const float strip = 12, plot = size.y - strip - 2;
  ImGui::InvisibleButton("##tf", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  const double lo = view.valueRange[0], span = std::max(view.valueRange[1] - lo, 1e-300);
  plotCorner_ = {o.x, o.y};
  plotWidth_ = size.x;
  plotHeight_ = plot;
  valueLo_ = lo;
  valueSpan_ = span;
  auto x = [&](double value) { return o.x + float((value - lo) / span) * size.x; };
  // Opacities above the axis' top are drawn at the top (and dragging there sets the top).
  auto y = [&](double opacity) { return o.y + (1 - std::min(float(opacity) / axisTop, 1.0f)) * plot; };
  auto valueAt = [&](float px) { return lo + std::clamp((px - o.x) / size.x, 0.0f, 1.0f) * span; };
  auto opacityAt = [&](float py) { return double(std::clamp(1 - (py - o.y) / plot, 0.0f, 1.0f) * axisTop); };

  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(o, ImVec2(o.x + size.x, o.y + plot), IM_COL32(30, 30, 36, 255));
  const size_t bins = view.histogram.size();
  for (size_t b = 0; b < bins; ++b) {
    const float left = o.x + size.x * float(b) / float(bins), right = o.x + size.x * float(b + 1) / float(bins);
    draw->AddRectFilled(ImVec2(left, o.y + (1 - view.histogram[b]) * plot), ImVec2(right, o.y + plot),
                        IM_COL32(90, 90, 105, 255));
  }
  for (int i = 0; i < kColorSlices; ++i) {
    const float left = o.x + size.x * float(i) / kColorSlices, right = o.x + size.x * float(i + 1) / kColorSlices;
    draw->AddRectFilled(ImVec2(left, o.y + plot + 2), ImVec2(right, o.y + size.y),
                        screenColor(evaluate(tf, lo + span * (i + 0.5) / kColorSlices)));
  }

  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int nearest = -1;
  float best = kPickRadius * kPickRadius;
  for (size_t i = 0; i < tf.opacity.size(); ++i) {
    const float dx = x(tf.opacity[i].value) - mouse.x, dy = y(tf.opacity[i].opacity) - mouse.y;
    if (hovered && dx * dx + dy * dy < best) best = dx * dx + dy * dy, nearest = int(i);
  }
  bool changed = false;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    dragging = nearest >= 0 ? nearest : int(addOpacityPoint(tf, valueAt(mouse.x), opacityAt(mouse.y)));
    changed = nearest < 0;
  }
  if (dragging >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left) && size_t(dragging) < tf.opacity.size()) {
    const OpacityPoint before = tf.opacity[size_t(dragging)];
    moveOpacityPoint(tf, size_t(dragging), valueAt(mouse.x), opacityAt(mouse.y));
    const OpacityPoint& after = tf.opacity[size_t(dragging)];
    changed |= after.value != before.value || after.opacity != before.opacity;
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) dragging = -1;
  if (hovered && nearest >= 0 && ImGui::IsMouseClicked(ImGuiMouseButton_Right))
    changed |= removeOpacityPoint(tf, size_t(nearest)), nearest = -1;

  // The curve: flat beyond the end points, as evaluate() holds them.
  ImVec2 previous(o.x, y(tf.opacity.front().opacity));
  for (const OpacityPoint& p : tf.opacity) {
    const ImVec2 at(x(p.value), y(p.opacity));
    draw->AddLine(previous, at, IM_COL32(235, 235, 240, 255), 2);
    previous = at;
  }
  draw->AddLine(previous, ImVec2(o.x + size.x, previous.y), IM_COL32(235, 235, 240, 255), 2);
  for (size_t i = 0; i < tf.opacity.size(); ++i) {
    const OpacityPoint& p = tf.opacity[i];
    const bool active = int(i) == nearest || int(i) == dragging;
    draw->AddCircleFilled(ImVec2(x(p.value), y(p.opacity)), active ? 6 : 4, screenColor(evaluate(tf, p.value)));
    draw->AddCircle(ImVec2(x(p.value), y(p.opacity)), active ? 6 : 4, IM_COL32(255, 255, 255, 255));
  }
  if (nearest >= 0 || dragging >= 0) {
    const OpacityPoint& p = tf.opacity[size_t(dragging >= 0 ? dragging : nearest)];
    ImGui::SetTooltip("value %g, opacity %.3f", p.value, p.opacity);
  }
  return changed;
}

std::array<float, 2> TransferFunctionPanel::screenAt(double value, double opacity) const {
  return {plotCorner_[0] + float((value - valueLo_) / valueSpan_) * plotWidth_,
          plotCorner_[1] + (1 - std::min(float(opacity) / axisTop, 1.0f)) * plotHeight_};
}

}  // namespace topovol
