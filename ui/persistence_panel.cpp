// Drawing the persistence curve and diagram with the threshold line.
#include "ui/persistence_panel.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>

#include <imgui.h>

#include "ui/plot_axes.h"

namespace topovol {

PersistenceChoice PersistencePanel::draw(const Topology& topology, TreeType treeShown, MeshConvention meshShown,
                                         double fraction, size_t segmentCount, const char* busy) {
  PersistenceChoice choice;
  int tree = int(treeShown);
  const char* trees[] = {"join", "split", "contour"};
  static_assert(int(TreeType::Join) == 0 && int(TreeType::Split) == 1 && int(TreeType::Contour) == 2);
  if (ImGui::Combo("tree", &tree, trees, 3) && tree != int(treeShown)) choice.tree = TreeType(tree);
  int mesh = int(meshShown);
  const char* meshes[] = {"freudenthal (TTK)", "trilinear (as rendered)"};
  static_assert(int(MeshConvention::Freudenthal) == 0 && int(MeshConvention::Trilinear) == 1);
  if (ImGui::Combo("mesh", &mesh, meshes, 2) && mesh != int(meshShown)) choice.mesh = MeshConvention(mesh);
  if (busy) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%s", busy);

  const auto& range = topology.valueRange;
  const double span = std::max(range[1] - range[0], 1e-300);
  if (curve_.empty()) {
    const std::vector<CurvePoint> points = persistenceCurve(topology.pairs);
    for (int i = 0; i < kCurveSamples; ++i) {  // pairs with persistence >= each fraction of the range
      const double t = (range[1] - range[0]) * i / (kCurveSamples - 1);
      auto p = std::lower_bound(points.begin(), points.end(), t,
                                [](const CurvePoint& c, double x) { return c.threshold < x; });
      curve_.push_back(p == points.end() ? 0.0f : float(std::log10(1.0 + double(p->pairCount))));
    }
  }
  float slider = float(fraction);
  if (ImGui::SliderFloat("threshold", &slider, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic))
    choice.threshold = slider;
  // "About N segments": the threshold leaving the count nearest N; "suggested": the volume's.
  int wanted = int(std::min<size_t>(segmentCount, 1 << 30));
  ImGui::SetNextItemWidth(110);
  const double width = absoluteThreshold(topology, 1);  // of the value range, as fractions count
  if (ImGui::InputInt("segments (about)", &wanted, 1, 10, ImGuiInputTextFlags_EnterReturnsTrue) && width > 0)
    choice.threshold = thresholdForSegmentCount(topology, size_t(std::max(wanted, 1))) / width;
  ImGui::SameLine();
  if (ImGui::Button("suggested") && width > 0) choice.threshold = suggestedThreshold(topology) / width;

  // The diagram: each pair at (birth, death), the pairs that survive the threshold beyond the lines
  // |death - birth| = threshold. The most persistent kDiagramPairs are drawn (a noisy field has
  // hundreds of thousands).
  if (diagram_.empty()) {
    std::vector<PersistencePair> pairs = topology.pairs;
    const size_t n = std::min(pairs.size(), size_t(kDiagramPairs));
    std::partial_sort(
        pairs.begin(), pairs.begin() + std::ptrdiff_t(n), pairs.end(),
        [](const PersistencePair& a, const PersistencePair& b) { return a.persistence() > b.persistence(); });
    for (size_t i = 0; i < n; ++i)
      diagram_.push_back(
          {float((pairs[i].birthValue - range[0]) / span), float((pairs[i].deathValue - range[0]) / span)});
  }
  // The two plots share the rest of the panel: the curve two fifths, the diagram the rest.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float curveHeight = std::max(90.0f, 0.4f * avail.y), diagramHeight = std::max(120.0f, avail.y - curveHeight - 8);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImU32 threshold = IM_COL32(255, 200, 60, 255);
  {
    const ImVec2 o = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##curve", ImVec2(avail.x, curveHeight));
    const float highest = curve_.empty() ? 1 : std::max(*std::max_element(curve_.begin(), curve_.end()), 0.3f);
    const std::array<float, 4> frame =
        drawPlotFrame({o.x, o.y}, {avail.x, curveHeight}, {0, span, "persistence"}, {0, highest, "pairs", true});
    const float l = frame[0], t = frame[1], r = frame[2], b = frame[3];
    std::vector<ImVec2> line;
    for (size_t i = 0; i < curve_.size(); ++i)
      line.push_back(ImVec2(l + (r - l) * float(i) / float(curve_.size() - 1), b - (b - t) * curve_[i] / highest));
    draw->AddPolyline(line.data(), int(line.size()), IM_COL32(200, 210, 230, 255), 0, 1.5f);
    const float x = l + float(fraction) * (r - l);
    draw->AddLine(ImVec2(x, t), ImVec2(x, b), threshold, 2.0f);
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    if (ImGui::IsItemHovered() && mouse.x >= l && mouse.x <= r && !curve_.empty()) {
      const size_t i = size_t(std::lround((mouse.x - l) / (r - l) * float(curve_.size() - 1)));
      ImGui::SetTooltip("persistence %s: %.0f pairs above", tickLabel(span * double(i) / double(curve_.size() - 1)).c_str(),
                        std::pow(10.0, double(curve_[std::min(i, curve_.size() - 1)])) - 1);
    }
  }
  {
    const ImVec2 o = ImGui::GetCursorScreenPos();
    const float side = std::min(avail.x, diagramHeight + 60);  // the data area about square
    ImGui::InvisibleButton("##diagram", ImVec2(side, diagramHeight));
    const std::array<float, 4> frame =
        drawPlotFrame({o.x, o.y}, {side, diagramHeight}, {range[0], range[1], "birth"}, {range[0], range[1], "death"});
    const float l = frame[0], t = frame[1], r = frame[2], b = frame[3];
    auto at = [&](float px, float py) { return ImVec2(l + px * (r - l), b - py * (b - t)); };
    draw->AddLine(at(0, 0), at(1, 1), IM_COL32(120, 120, 130, 255));
    const float f = float(fraction);
    draw->AddLine(at(0, f), at(1 - f, 1), threshold, 2.0f);
    draw->AddLine(at(f, 0), at(1, 1 - f), threshold, 2.0f);
    for (const auto& [bx, dy] : diagram_)
      draw->AddRectFilled(at(bx, dy), ImVec2(at(bx, dy).x + 2, at(bx, dy).y + 2),
                          std::abs(dy - bx) >= f ? IM_COL32(255, 255, 255, 255) : IM_COL32(110, 110, 120, 255));
  }
  return choice;
}

}  // namespace topovol
