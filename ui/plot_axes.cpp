// Tick values and the plot frame.
#include "ui/plot_axes.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <imgui.h>

namespace topovol {

std::vector<double> niceTicks(double lo, double hi, int most) {
  if (!(hi > lo) || !std::isfinite(hi - lo)) return {lo};
  most = std::max(most, 2);
  // The smallest 1-2-5 step that leaves at most `most` multiples in the range.
  double decade = std::pow(10.0, std::floor(std::log10((hi - lo) / (most - 1))) - 1);
  for (int round = 0; round < 4; ++round, decade *= 10)
    for (const double m : {1.0, 2.0, 5.0}) {
      const double step = m * decade, first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
      if (!(last - first + 1 <= most) || last < first) continue;
      std::vector<double> ticks;
      for (double k = first; k <= last; ++k) ticks.push_back(k == 0 ? 0.0 : k * step);
      return ticks;
    }
  return {lo};
}

std::vector<double> decadeTicks(double highest) {
  std::vector<double> ticks{1};
  while (ticks.back() < highest && ticks.size() < 20) ticks.push_back(ticks.back() * 10);
  return ticks;
}

std::string tickLabel(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", value);
  return text;
}

std::array<float, 4> drawPlotFrame(std::array<float, 2> corner, std::array<float, 2> size, const Axis& x,
                                   const Axis& y) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float line = ImGui::GetTextLineHeight(), digit = ImGui::CalcTextSize("0").x;
  // Room on the left for the y values and title, below for the x values and title.
  const float left = corner[0] + digit * 6 + line + 4, bottom = corner[1] + size[1] - 2 * line - 4;
  const float right = corner[0] + size[0] - digit * 2, top = corner[1] + line / 2;
  const ImU32 frame = IM_COL32(120, 120, 130, 255), text = IM_COL32(170, 180, 200, 255);
  draw->AddRect(ImVec2(left, top), ImVec2(right, bottom), frame);
  auto position = [](const Axis& a, double v) {
    const double p = a.logCounts ? std::log10(1 + v) : v;
    return a.hi > a.lo ? (p - a.lo) / (a.hi - a.lo) : 0.5;
  };
  auto ticksOf = [](const Axis& a, int most) {
    if (!a.logCounts) return niceTicks(a.lo, a.hi, most);
    const std::vector<double> all = decadeTicks(std::pow(10.0, a.hi) - 1);
    std::vector<double> every;  // every k-th decade, as many as there is room for
    const size_t k = (all.size() + size_t(most) - 1) / size_t(most);
    for (size_t i = 0; i < all.size(); i += k) every.push_back(all[i]);
    return every;
  };
  for (const double v : ticksOf(x, std::max(2, int((right - left) / (digit * 7))))) {
    const float px = left + float(position(x, v)) * (right - left);
    if (px < left - 0.5f || px > right + 0.5f) continue;
    draw->AddLine(ImVec2(px, bottom), ImVec2(px, bottom + 4), frame);
    const std::string label = tickLabel(v);
    const float w = ImGui::CalcTextSize(label.c_str()).x;
    draw->AddText(ImVec2(std::clamp(px - w / 2, left - w / 2, right - w), bottom + 4), text, label.c_str());
  }
  for (const double v : ticksOf(y, std::max(2, int((bottom - top) / (line * 2))))) {
    const float py = bottom - float(position(y, v)) * (bottom - top);
    if (py < top - 0.5f || py > bottom + 0.5f) continue;
    draw->AddLine(ImVec2(left - 4, py), ImVec2(left, py), frame);
    const std::string label = tickLabel(v);
    const float w = ImGui::CalcTextSize(label.c_str()).x;
    draw->AddText(ImVec2(left - 6 - w, py - line / 2), text, label.c_str());
  }
  const float xw = ImGui::CalcTextSize(x.title.c_str()).x;
  draw->AddText(ImVec2((left + right) / 2 - xw / 2, bottom + line + 4), text, x.title.c_str());
  // ImGui draws no rotated text: the y title stands in letters down the left edge.
  for (size_t i = 0; i < y.title.size(); ++i) {
    const char c[2] = {y.title[i], 0};
    const float py = (top + bottom) / 2 - float(y.title.size()) * line * 0.45f + float(i) * line * 0.9f;
    if (py + line <= bottom) draw->AddText(ImVec2(corner[0], py), text, c);
  }
  return {left, top, right, bottom};
}

}  // namespace topovol
