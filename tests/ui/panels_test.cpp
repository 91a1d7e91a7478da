// The panels without a window (Dear ImGui with no backend): docked, they fill the window in two
// columns and follow its size; one the user moves floats where put; docking puts it back.
#include "ui/panels.h"

#include <catch2/catch.hpp>

#include <imgui.h>

#include "tests/support/session_loop.h"

using namespace topovol;

namespace {

struct HeadlessImGui {
  HeadlessImGui() {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);  // the font atlas, built
  }
  ~HeadlessImGui() { ImGui::DestroyContext(); }
};

struct Box {
  float x, y, w, h;
};

// One frame of the panels at the session's image size; the boxes of the panels asked for.
std::vector<Box> frame(Panels& panels, Session& s, const std::vector<const char*>& names) {
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(float(s.imageSize[0]), float(s.imageSize[1]));
  io.DeltaTime = 1.0f / 60;
  ImGui::NewFrame();
  panels.draw(s);
  std::vector<Box> boxes;
  for (const char* name : names) {
    ImGui::Begin(name);  // the panel drawn this frame: appends nothing, tells where it is
    boxes.push_back({ImGui::GetWindowPos().x, ImGui::GetWindowPos().y, ImGui::GetWindowSize().x,
                     ImGui::GetWindowSize().y});
    ImGui::End();
  }
  ImGui::Render();
  return boxes;
}

}  // namespace

TEST_CASE("docked panels fill the window and follow its size, and a moved one floats until docked", "[ui]") {
  HeadlessImGui imgui;
  Session s({});
  test::openAndWait(s, std::string(TOPOVOL_SOURCE_DIR) + "/scenes/default.json");
  Panels panels;
  const std::vector<const char*> names{"Render", "Segments", "Persistence", "Tree", "Transfer functions"};
  for (const std::array<int, 2> size : {std::array<int, 2>{1280, 720}, std::array<int, 2>{1600, 900}}) {
    s.imageSize = size;
    frame(panels, s, names);
    const std::vector<Box> b = frame(panels, s, names);
    const float w = float(size[0]), h = float(size[1]);
    INFO(size[0] << "x" << size[1]);
    // Left column from the top to the bottom, 10 px margins (give or take ImGui's whole pixels);
    // the right one against the right edge.
    CHECK(b[0].x == 10);
    CHECK(b[0].y == 10);
    CHECK(b[2].y + b[2].h == Approx(h - 10).margin(1));
    CHECK(b[1].y > b[0].y + b[0].h);
    CHECK(b[2].y > b[1].y + b[1].h);
    CHECK(b[3].x + b[3].w == Approx(w - 10).margin(1));
    CHECK(b[4].x == b[3].x);
    CHECK(b[4].y + b[4].h == Approx(h - 10).margin(1));
  }
  // The user moves the tree: it stays where put as the window changes size; the rest follow.
  ImGui::SetWindowPos("Tree", ImVec2(500, 300));
  frame(panels, s, names);
  CHECK(panels.floating(Panels::kTree));
  CHECK_FALSE(panels.floating(Panels::kRender));
  s.imageSize = {1280, 720};
  frame(panels, s, names);
  std::vector<Box> b = frame(panels, s, names);
  CHECK(b[3].x == 500);
  CHECK(b[3].y == 300);
  CHECK(b[4].x + b[4].w == Approx(1270).margin(1));
  panels.dock();
  frame(panels, s, names);
  b = frame(panels, s, names);
  CHECK_FALSE(panels.floating(Panels::kTree));
  CHECK(b[3].x + b[3].w == Approx(1270).margin(1));
  CHECK(b[3].y == 10);
}
