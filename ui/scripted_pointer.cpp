// Feeding the script's mouse to ImGui.
#include "ui/scripted_pointer.h"

#include <imgui.h>

namespace topovol {

void ScriptedPointer::click(const Place& at, bool right, bool ctrl) {
  states_.push_back({at, false, false, ctrl});
  states_.push_back({at, !right, right, ctrl});
  states_.push_back({at, false, false, ctrl});  // ctrl held through the release, as a hand does
  if (ctrl) states_.push_back({at, false, false, false});
}

void ScriptedPointer::drag(const Place& from, const Place& to) {
  constexpr int kMoves = 8;
  states_.push_back({from, false, false, false});
  for (int i = 0; i <= kMoves; ++i) {
    const float t = float(i) / kMoves;
    auto between = [from, to, t] {
      const std::array<float, 2> a = from(), b = to();
      return std::array<float, 2>{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
    };
    states_.push_back({between, true, false, false});
  }
  states_.push_back({to, false, false, false});
}

void ScriptedPointer::wheel(const Place& at, float notches) {
  states_.push_back({at});
  states_.push_back({at, false, false, false, notches});
}

void ScriptedPointer::feed(ImGuiIO& io) {
  fedThisFrame_ = !states_.empty();
  if (states_.empty()) return;
  const State s = states_.front();
  states_.pop_front();
  const std::array<float, 2> at = s.at();
  io.MousePos = ImVec2(at[0], at[1]);
  io.MouseDown[0] = s.left;
  io.MouseDown[1] = s.right;
  io.KeyCtrl = s.ctrl;
  io.MouseWheel += s.wheel;
}

}  // namespace topovol
