// The window's panels over the image: render settings and files, the segment list, persistence,
// the tree widget and the transfer functions. They draw a Session and make their edits through it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "ui/persistence_panel.h"
#include "ui/scripted_pointer.h"
#include "ui/session.h"
#include "ui/transfer_function_panel.h"
#include "ui/tree_panel.h"

namespace topovol {

struct Panels {
  PersistencePanel persistence;
  TreePanel tree;
  TransferFunctionPanel transferFunctions;
  ScriptedPointer pointer;  // the script's mouse, fed to ImGui by the window

  // Draws every panel (between ImGui::NewFrame and ImGui::Render).
  void draw(Session& session);
  // Whether the panels have been drawn for the scene open now (scripted clicks need the layout).
  bool drawnFor(const Session& session) const { return drawnScene_ == session.sceneVersion; }

  // Docking: the panels fill the window in two columns (Render, Segments, Persistence on the left;
  // Tree, Transfer functions on the right) and follow its size, each until the user moves or
  // resizes it (then it floats where put); dock() puts every panel back in its column. (Dear
  // ImGui's own docking is in its docking branch, which Debian 12 does not ship.)
  enum Panel { kRender, kSegments, kPersistence, kTree, kFunctions, kPanels };
  void dock();
  bool floating(Panel panel) const { return places_[size_t(panel)].floating; }

 private:
  void follow(const Session& session);  // forgets the layouts of what the session replaced
  void scenePanel(Session& session);
  void segmentsPanel(Session& session);
  void pathSettings(Session& session);  // in the scene panel, in path mode
  void persistencePanel(Session& session);
  void treePanel(Session& session);
  void transferFunctionPanel(Session& session);

  // Begins panel `panel` (ImGui::Begin), placed at pos and size while docked.
  void beginPanel(int panel, const char* name, std::array<float, 2> pos, std::array<float, 2> size, int flags = 0);

  struct Place {  // where a docked panel was put last; floating: the user moved or resized it
    std::array<float, 2> pos{-1, -1}, size{0, 0};
    bool floating = false;
  };
  std::array<Place, kPanels> places_{};
  static constexpr uint32_t kListedSegments = 256;      // the Segments panel lists the first ones
  std::vector<std::vector<float>> segmentHistograms_;  // theirs, log-scaled (logHistogram), by segment
  std::vector<std::array<float, 4>> colours_;          // each segment's line and bars this frame

  std::array<char, 1024> openField_{};
  std::string fieldPath_;  // the session's loadingPath last copied into openField_
  std::string skyMapField_;  // the path tracer's sky map being typed
  uint64_t drawnScene_ = 0, plottedTopology_ = 0, laidOutSegmentation_ = 0;
};

}  // namespace topovol
