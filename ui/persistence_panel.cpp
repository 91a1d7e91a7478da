// Drawing the persistence curve and diagram with the threshold line.
#include "ui/persistence_panel.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include <imgui.h>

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
  ImGui::PlotLines("##curve", curve_.data(), int(curve_.size()), 0, "pairs (log10) above the threshold", 0.0f, FLT_MAX,
                   ImVec2(340, 100));
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  const float x = lo.x + float(fraction) * (hi.x - lo.x);
  ImGui::GetWindowDrawList()->AddLine(ImVec2(x, lo.y), ImVec2(x, hi.y), IM_COL32(255, 200, 60, 255), 2.0f);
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

  // The diagram: each pair at (birth, death), the pairs that survive the threshold above the line
  // death = birth + threshold. The most persistent kDiagramPairs are drawn (a noisy field has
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
  const float size = 160;
  const ImVec2 o = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##diagram", ImVec2(size, size));
  ImDrawList* draw = ImGui::GetWindowDrawList();
  auto at = [&](float px, float py) { return ImVec2(o.x + px * size, o.y + (1 - py) * size); };
  draw->AddRect(o, ImVec2(o.x + size, o.y + size), IM_COL32(120, 120, 130, 255));
  draw->AddLine(at(0, 0), at(1, 1), IM_COL32(120, 120, 130, 255));
  const float t = float(fraction);
  draw->AddLine(at(0, t), at(1 - t, 1), IM_COL32(255, 200, 60, 255), 2.0f);
  for (const auto& [bx, dy] : diagram_)
    draw->AddRectFilled(at(bx, dy), ImVec2(at(bx, dy).x + 2, at(bx, dy).y + 2),
                        dy - bx >= t ? IM_COL32(255, 255, 255, 255) : IM_COL32(110, 110, 120, 255));
  return choice;
}

}  // namespace topovol
