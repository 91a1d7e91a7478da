// Drawing the window's panels with Dear ImGui.
#include "ui/panels.h"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

#include "render/output/output.h"
#include "render/scene/scene.h"

namespace topovol {

namespace {

// Writes a file from a button: a failure is shown in the panel, the session goes on.
template <class F> void saveTo(Session& s, const std::string& path, F&& write) {
  try {
    write();
    s.message = "wrote " + path;
  } catch (const std::exception& e) {
    s.message = e.what();
  }
}

}  // namespace

void Panels::follow(const Session& s) {
  if (fieldPath_ != s.loadingPath) {
    fieldPath_ = s.loadingPath;
    std::snprintf(openField_.data(), openField_.size(), "%s", fieldPath_.c_str());
  }
  if (drawnScene_ != s.sceneVersion) transferFunctions = {};
  if (plottedTopology_ != s.topologyVersion) persistence.reset();
  if (laidOutSegmentation_ != s.segmentationVersion && s.loaded())
    tree.layout(s.data.topology.tree, *s.segmentation, s.data.topology.valueRange);
  plottedTopology_ = s.topologyVersion;
  laidOutSegmentation_ = s.segmentationVersion;
}

void Panels::draw(Session& s) {
  follow(s);
  scenePanel(s);
  if (!s.loaded()) return;
  segmentsPanel(s);
  persistencePanel(s);
  treePanel(s);
  transferFunctionPanel(s);
  drawnScene_ = s.sceneVersion;
}

// Render settings, saving, and opening another scene or volume.
void Panels::scenePanel(Session& s) {
  ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 170), ImGuiCond_FirstUseEver);
  ImGui::Begin("Render");
  ImGui::SetNextItemWidth(240);
  ImGui::InputText("##open", openField_.data(), openField_.size());
  ImGui::SameLine();
  ImGui::BeginDisabled(s.opening());
  if (ImGui::Button("open")) s.open(openField_.data());
  ImGui::EndDisabled();
  if (s.opening()) {
    // The stage and its share done (sweeps and the like; 0 where a stage does not count).
    const Progress::Snapshot p = s.jobProgress->snapshot();
    const float fraction = p.total > 0 ? std::clamp(float(p.done) / float(p.total), 0.0f, 1.0f) : 0.0f;
    ImGui::ProgressBar(fraction, ImVec2(-1, 0), progressText(p).c_str());
  }
  if (!s.loadError.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.4f, 0.3f, 1));
    ImGui::TextWrapped("%s", s.loadError.c_str());
    ImGui::PopStyleColor();
  }
  if (!s.loaded()) {
    if (!s.opening() && s.loadError.empty()) ImGui::TextUnformatted("open a scene (.json) or a volume file");
    ImGui::End();
    return;
  }
  RenderSettings& r = s.scene.render;
  ImGui::Text("passes %d / %d, %.1f ms per pass", s.frame().passes, r.passes, s.frame().msPerPass);
  float stepSize = float(r.step);
  if (ImGui::SliderFloat("step (voxels)", &stepSize, 0.1f, 4.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) {
    r.step = stepSize;
    s.changed();
  }
  if (ImGui::Checkbox("shading", &r.shading)) s.changed();
  bool exact = r.boundary == RenderSettings::Boundary::Exact;
  if (ImGui::Checkbox("exact boundaries", &exact)) s.setBoundary(exact);
  ImGui::SameLine();
  std::array<float, 3> background{float(r.background[0]), float(r.background[1]), float(r.background[2])};
  if (ImGui::ColorEdit3("background", background.data(), ImGuiColorEditFlags_NoInputs)) {
    for (int c = 0; c < 3; ++c) r.background[c] = background[c];
    s.changed();
  }
  if (!s.frame().error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", s.frame().error.c_str());
  if (ImGui::Button("save scene")) saveTo(s, s.sessionPath, [&] { saveScene(s.shownScene(), s.sessionPath); });
  ImGui::SameLine();
  if (ImGui::Button("save image")) saveTo(s, s.imagePath, [&] { writeImage(s.frame().image, s.imagePath); });
  if (!s.message.empty()) ImGui::TextUnformatted(s.message.c_str());
  ImGui::End();
}

void Panels::segmentsPanel(Session& s) {
  ImGui::SetNextWindowPos(ImVec2(10, 190), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 160), ImGuiCond_FirstUseEver);
  ImGui::Begin("Segments");
  const auto& segments = s.segmentation->segments;
  for (uint32_t id = 0; id < segments.size() && id < 256; ++id) {
    bool shown = std::find(s.scene.hidden.begin(), s.scene.hidden.end(), id) == s.scene.hidden.end();
    const std::string label =
        "segment " + std::to_string(id) + " (" + std::to_string(segments[id].stats.voxelCount) + " voxels)";
    if (ImGui::Checkbox(label.c_str(), &shown)) s.setHidden(id, !shown);
  }
  ImGui::End();
}

void Panels::persistencePanel(Session& s) {
  ImGui::SetNextWindowPos(ImVec2(10, 360), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 350), ImGuiCond_FirstUseEver);
  ImGui::Begin("Persistence");
  char busyText[96] = "";
  if (s.treeSeconds() >= 0)
    std::snprintf(busyText, sizeof busyText, "computing the tree... %.1f s", s.treeSeconds());
  else if (s.simplifying())
    std::snprintf(busyText, sizeof busyText, "simplifying...");
  const PersistenceChoice c = persistence.draw(s.data.topology, s.scene.tree, s.scene.mesh, s.scene.persistence,
                                               s.segmentCount(), busyText[0] ? busyText : nullptr);
  if (c.tree || c.mesh) s.setTree(c.tree.value_or(s.scene.tree), c.mesh.value_or(s.scene.mesh));
  if (c.threshold) s.setThreshold(*c.threshold);
  ImGui::End();
}

void Panels::treePanel(Session& s) {
  ImGui::SetNextWindowPos(ImVec2(float(s.imageSize[0]) - 370, 10), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 290), ImGuiCond_FirstUseEver);
  ImGui::Begin("Tree");
  if (const std::optional<TreeClick> click = tree.draw(s.data.topology.tree, *s.segmentation, s.selection))
    s.select(click->segment, click->add);
  if (ImGui::Button("clear selection")) s.clearSelection();
  ImGui::SameLine();
  ImGui::Text("%zu selected (ctrl-click adds)", s.selection.size());
  ImGui::End();
}

// The histogram under the editor counts the selected segments, or without a selection those of
// the transfer function edited.
void Panels::transferFunctionPanel(Session& s) {
  ImGui::SetNextWindowPos(ImVec2(float(s.imageSize[0]) - 370, 310), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 400), ImGuiCond_FirstUseEver);
  ImGui::Begin("Transfer functions");
  TransferFunctionPanel::View view;
  view.valueRange = s.data.topology.valueRange;
  view.histogram = s.histogram();
  view.histogramOf = std::to_string(s.histogramSegmentCount()) +
                     (s.selection.empty() ? " segments of this function" : " selected segments");
  view.selection = &s.selection;
  view.segmentCount = s.segmentCount();
  if (transferFunctions.draw(s.scene, s.editing, view)) s.changed();
  ImGui::End();
}

}  // namespace topovol
