// Drawing the window's panels with Dear ImGui.
#include "ui/panels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

#include "render/output/output.h"
#include "render/scene/scene.h"

namespace topovol {

namespace {

// Writes a file from a button: a failure is shown in the panel, the session goes on.
// Where the docked panels go: two columns filling the window's height.
struct Layout {
  float renderTop = 10, renderHeight = 215, segmentsTop, segmentsHeight, persistenceTop, persistenceHeight;
  float treeHeight, functionsHeight;
};

Layout layout(const Session& s) {
  const float h = std::max(float(s.imageSize[1]), 400.0f);
  Layout l;
  l.segmentsTop = l.renderTop + l.renderHeight + 10;
  l.segmentsHeight = std::max(90.0f, 0.25f * (h - l.segmentsTop - 20));
  l.persistenceTop = l.segmentsTop + l.segmentsHeight + 10;
  l.persistenceHeight = h - l.persistenceTop - 10;
  l.treeHeight = std::round(0.42f * (h - 30));
  l.functionsHeight = h - l.treeHeight - 30;
  return l;
}

// A text field editing `path` (where a save button writes), as wide as the panel leaves.
void pathField(const char* id, std::string& path) {
  std::array<char, 1024> text{};
  path.copy(text.data(), text.size() - 1);
  ImGui::SetNextItemWidth(std::max(ImGui::GetContentRegionAvail().x - 100, 80.0f));
  if (ImGui::InputText(id, text.data(), text.size())) path = text.data();
}

template <class F> void saveTo(Session& s, const std::string& path, F&& write) {
  try {
    write();
    s.message = "wrote " + path;
  } catch (const std::exception& e) {
    s.message = e.what();
  }
}

// Each segment's line in the tree: its group's transfer function at the middle of its values,
// faint where hidden.
std::vector<std::array<float, 4>> segmentColours(const Scene& scene, const Segmentation& segmentation) {
  const size_t n = segmentation.segments.size();
  const std::vector<GroupId> groups = segmentGroups(scene, n);
  const std::vector<char> shown = shownSegments(scene, n);
  std::vector<std::array<float, 4>> out(n);
  for (size_t i = 0; i < n; ++i) {
    const RegionStats& st = segmentation.segments[i].stats;
    const Rgba c = evaluate(groupTransferFunction(scene, groups[i]), 0.5 * (st.valueMin + st.valueMax));
    out[i] = {c.rgb[0], c.rgb[1], c.rgb[2], shown[i] ? 1.0f : 0.3f};
  }
  return out;
}

// A small value histogram (values in [0, 1] by bin) as bars in `colour` (linear RGB, alpha) over
// a dark box, a text line high.
void drawHistogram(const std::vector<float>& bins, const std::array<float, 4>& colour) {
  const float h = ImGui::GetTextLineHeight(), w = 64;
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::Dummy(ImVec2(w, h));
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(o, ImVec2(o.x + w, o.y + h), IM_COL32(30, 32, 40, 255));
  const ImU32 c = ImGui::ColorConvertFloat4ToU32(
      ImVec4(linearToSrgb(colour[0]), linearToSrgb(colour[1]), linearToSrgb(colour[2]), colour[3]));
  const float bar = w / float(bins.size());
  for (size_t b = 0; b < bins.size(); ++b)
    if (bins[b] > 0)
      draw->AddRectFilled(ImVec2(o.x + float(b) * bar, o.y + h * (1 - bins[b])), ImVec2(o.x + float(b + 1) * bar, o.y + h), c);
}

}  // namespace

void Panels::beginPanel(int panel, const char* name, std::array<float, 2> pos, std::array<float, 2> size, int flags) {
  Place& p = places_[size_t(panel)];
  for (float* v : {&pos[0], &pos[1], &size[0], &size[1]}) *v = std::floor(*v);  // as ImGui keeps them
  // Docked, it goes where the layout says whenever that changes (the first frame, a new window size).
  const bool move = !p.floating && (pos != p.pos || size != p.size);
  ImGui::SetNextWindowPos(ImVec2(pos[0], pos[1]), move ? ImGuiCond_Always : ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(size[0], size[1]), move ? ImGuiCond_Always : ImGuiCond_FirstUseEver);
  ImGui::Begin(name, nullptr, flags);
  if (p.floating) return;
  // Moved or resized by the user since: it floats where put (collapsing it is neither).
  const ImVec2 at = ImGui::GetWindowPos(), extent = ImGui::GetWindowSize();
  const bool resized = !ImGui::IsWindowCollapsed() && (extent.x != p.size[0] || extent.y != p.size[1]);
  if (!move && (at.x != p.pos[0] || at.y != p.pos[1] || resized)) {
    p.floating = true;
  } else {
    p.pos = pos;
    p.size = size;
  }
}

void Panels::dock() {
  for (Place& p : places_) p = Place{};
}

void Panels::follow(const Session& s) {
  if (fieldPath_ != s.loadingPath) {
    fieldPath_ = s.loadingPath;
    std::snprintf(openField_.data(), openField_.size(), "%s", fieldPath_.c_str());
  }
  if (drawnScene_ != s.sceneVersion) transferFunctions = {};
  if (plottedTopology_ != s.topologyVersion) persistence.reset();
  if (laidOutSegmentation_ != s.segmentationVersion && s.loaded()) {
    tree.layout(s.data.topology.valueRange);
    segmentHistograms_.clear();  // each segment's, as the Segments panel draws it
    for (uint32_t id = 0; id < s.segmentCount() && id < kListedSegments; ++id)
      segmentHistograms_.push_back(logHistogram(s.histograms, {id}));
  }
  plottedTopology_ = s.topologyVersion;
  laidOutSegmentation_ = s.segmentationVersion;
}

void Panels::draw(Session& s) {
  follow(s);
  scenePanel(s);
  if (!s.loaded()) return;
  colours_ = segmentColours(s.scene, *s.segmentation);  // this frame's, for the list and the tree
  segmentsPanel(s);
  persistencePanel(s);
  treePanel(s);
  transferFunctionPanel(s);
  drawnScene_ = s.sceneVersion;
}

// Render settings, saving, and opening another scene or volume.
void Panels::scenePanel(Session& s) {
  const Layout l = layout(s);
  beginPanel(kRender, "Render", {10, l.renderTop}, {360, l.renderHeight});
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
  if (const std::optional<Progress::Snapshot> b = s.renderBuild()) {
    const std::string text = "building " + b->stage + " (" + std::to_string(b->done + 1) + "/" +
                             std::to_string(b->total) + "), " + std::to_string(int(b->seconds)) + " s";
    ImGui::ProgressBar(b->total > 0 ? float(b->done) / float(b->total) : 0, ImVec2(-1, 0), text.c_str());
  }
  ImGui::Text("passes %d / %d, %.1f ms per pass", s.frame().passes, r.passes, s.frame().msPerPass);
  float stepSize = float(r.step);
  if (ImGui::SliderFloat("step (voxels)", &stepSize, 0.1f, 4.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) {
    r.step = stepSize;
    s.changed();
  }
  if (ImGui::Checkbox("shading", &r.shading)) s.changed();
  ImGui::SameLine();
  bool preintegrated = r.classification == RenderSettings::Classification::Preintegrated;
  if (ImGui::Checkbox("pre-integrated", &preintegrated)) s.setClassification(preintegrated);
  bool exact = r.boundary == RenderSettings::Boundary::Exact;
  if (ImGui::Checkbox("exact boundaries", &exact)) s.setBoundary(exact);
  ImGui::SameLine();
  bool path = r.mode == RenderSettings::Mode::Path;
  if (ImGui::Checkbox("path tracing", &path)) s.setMode(path);
  if (path) pathSettings(s);
  ImGui::SameLine();
  std::array<float, 3> background{float(r.background[0]), float(r.background[1]), float(r.background[2])};
  if (ImGui::ColorEdit3("background", background.data(), ImGuiColorEditFlags_NoInputs)) {
    for (int c = 0; c < 3; ++c) r.background[c] = background[c];
    s.changed();
  }
  if (const char* caveat = exactBoundaryCaveat(s.scene.mesh); exact && *caveat) {
    ImGui::TextDisabled("exact boundaries assume the trilinear mesh (hover)");
    if (ImGui::IsItemHovered()) {
      ImGui::BeginTooltip();
      ImGui::PushTextWrapPos(ImGui::GetFontSize() * 30);
      ImGui::TextUnformatted(caveat);
      ImGui::PopTextWrapPos();
      ImGui::EndTooltip();
    }
  }
  if (!s.frame().error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", s.frame().error.c_str());
  pathField("##scene path", s.sessionPath);
  ImGui::SameLine();
  if (ImGui::Button("save scene")) saveTo(s, s.sessionPath, [&] { s.saveSceneTo(s.sessionPath); });
  pathField("##image path", s.imagePath);
  ImGui::SameLine();
  if (ImGui::Button("save image")) saveTo(s, s.imagePath, [&] { writeImage(s.frame().image, s.imagePath); });
  if (std::any_of(places_.begin(), places_.end(), [](const Place& p) { return p.floating; }) &&
      ImGui::Button("dock the panels"))
    dock();
  if (!s.message.empty()) ImGui::TextWrapped("%s", s.message.c_str());
  ImGui::End();
}

// The path tracer's light: bounces, density, the sun's strength (white) and the sky: its colours
// or an EXR map, its strength and turn.
void Panels::pathSettings(Session& s) {
  PathSettings& p = s.scene.render.path;
  bool changed = ImGui::SliderInt("bounces", &p.maxBounces, 0, 16);
  float density = float(p.densityScale), sun = float(p.sun[1]);
  if (ImGui::SliderFloat("density", &density, 0.01f, 100, "%.3g", ImGuiSliderFlags_Logarithmic))
    p.densityScale = density, changed = true;
  if (ImGui::SliderFloat("sun", &sun, 0, 20, "%.2f")) p.sun = {sun, sun, sun}, changed = true;
  if (p.skyMap.empty()) {
    for (auto [name, sky] : {std::pair{"sky top", &p.skyTop}, std::pair{"sky bottom", &p.skyBottom}}) {
      std::array<float, 3> c{float((*sky)[0]), float((*sky)[1]), float((*sky)[2])};
      if (ImGui::ColorEdit3(name, c.data(), ImGuiColorEditFlags_NoInputs | ImGuiColorEditFlags_HDR)) {
        *sky = {c[0], c[1], c[2]};
        changed = true;
      }
      ImGui::SameLine();
    }
  }
  changed |= ImGui::Checkbox("sky visible", &p.skyVisible);
  pathField("##sky map", skyMapField_);
  ImGui::SameLine();
  if (ImGui::Button("sky map")) {
    try {
      s.setSkyMap(skyMapField_);
    } catch (const std::exception& e) {
      s.message = e.what();
    }
  }
  if (!p.skyMap.empty()) {
    ImGui::TextUnformatted(p.skyMap.c_str());
    float strength = float(p.skyStrength), turn = float(p.skyRotationDegrees);
    if (ImGui::SliderFloat("sky strength", &strength, 0, 100, "%.3g", ImGuiSliderFlags_Logarithmic))
      p.skyStrength = strength, changed = true;
    if (ImGui::SliderFloat("sky turn", &turn, -180, 180, "%.0f deg")) p.skyRotationDegrees = turn, changed = true;
    if (ImGui::Button("gradient sky")) s.setSkyMap("");
  }
  if (changed) s.changed();
}

void Panels::segmentsPanel(Session& s) {
  const Layout l = layout(s);
  beginPanel(kSegments, "Segments", {10, l.segmentsTop}, {360, l.segmentsHeight});
  // Each segment: shown or not, its value histogram in its group's colour (all on the volume's
  // value axis, so that they compare, as in the TopoVol report's Figure 3a), its size, value range
  // and group; a selected one is marked.
  const auto& segments = s.segmentation->segments;
  const std::vector<GroupId> groups = segmentGroups(s.scene, segments.size());
  const auto& range = s.data.topology.valueRange;
  ImGui::TextDisabled("histograms: values %.4g .. %.4g, log counts", range[0], range[1]);
  for (uint32_t id = 0; id < segments.size() && id < segmentHistograms_.size(); ++id) {
    ImGui::PushID(int(id));
    bool shown = std::find(s.scene.hidden.begin(), s.scene.hidden.end(), id) == s.scene.hidden.end();
    const bool selected = std::find(s.selection.begin(), s.selection.end(), id) != s.selection.end();
    if (ImGui::Checkbox("##shown", &shown)) s.setHidden(id, !shown);
    ImGui::SameLine();
    drawHistogram(segmentHistograms_[id], colours_[id]);
    const RegionStats& st = segments[id].stats;
    ImGui::SameLine();
    ImGui::Text("%s%u: %lld voxels, %.4g..%.4g, %s", selected ? "> " : "", id, static_cast<long long>(st.voxelCount),
                st.valueMin, st.valueMax, groups[id].isDefault() ? "default" : groupName(s.scene, groups[id]).c_str());
    ImGui::PopID();
  }
  if (segments.size() > kListedSegments)
    ImGui::Text("... %zu more (raise the threshold)", segments.size() - kListedSegments);
  ImGui::End();
}

void Panels::persistencePanel(Session& s) {
  const Layout l = layout(s);
  beginPanel(kPersistence, "Persistence", {10, l.persistenceTop}, {360, l.persistenceHeight});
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
  const Layout l = layout(s);
  // The wheel zooms the tree, it does not scroll the panel.
  beginPanel(kTree, "Tree", {float(s.imageSize[0]) - 370, 10}, {360, l.treeHeight}, ImGuiWindowFlags_NoScrollWithMouse);
  if (const std::optional<TreeClick> click =
          tree.draw(s.data.topology.tree, *s.segmentation, s.selection, colours_))
    s.select(click->segment, click->add);
  if (ImGui::Button("clear selection")) s.clearSelection();
  ImGui::SameLine();
  ImGui::Text("%zu selected (ctrl-click adds)", s.selection.size());
  ImGui::End();
}

// The histogram under the editor counts the selected segments, or without a selection those of
// the transfer function edited.
void Panels::transferFunctionPanel(Session& s) {
  const Layout l = layout(s);
  beginPanel(kFunctions, "Transfer functions", {float(s.imageSize[0]) - 370, l.treeHeight + 20}, {360, l.functionsHeight});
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
