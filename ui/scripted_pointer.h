// Scripted mouse input for the viewer's script: one mouse state a frame, fed to ImGui as if it
// came from GLFW, so that scripted clicks and drags go through the panels' real input handling.
// Positions are asked for when a state is fed, from the layout of the frame before (a step may
// have changed it).
#pragma once

#include <array>
#include <deque>
#include <functional>

struct ImGuiIO;

namespace topovol {

class ScriptedPointer {
 public:
  using Place = std::function<std::array<float, 2>()>;

  // A click: hover, press, release (ImGui sees hovering before the press, as with a real mouse).
  void click(const Place& at, bool right, bool ctrl);
  // Hover, press, move in steps, release.
  void drag(const Place& from, const Place& to);
  // Hover, then turn the wheel `notches` (up: positive).
  void wheel(const Place& at, float notches);

  // Feeds the next state to `io`: call between the backend's NewFrame and ImGui::NewFrame.
  void feed(ImGuiIO& io);
  // Whether states wait, or the panels have yet to see the one fed this frame.
  bool busy() const { return !states_.empty() || fedThisFrame_; }

 private:
  struct State {
    Place at;
    bool left = false, right = false, ctrl = false;
    float wheel = 0;
  };
  std::deque<State> states_;
  bool fedThisFrame_ = false;
};

}  // namespace topovol
