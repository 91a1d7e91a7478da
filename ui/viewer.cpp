// The window: GLFW and OpenGL show the CPU image (as an ImGui background image) and Dear ImGui's
// panels; the RenderWorker renders on its own thread.
#include "ui/viewer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>

#define GL_GLEXT_PROTOTYPES
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "render/output/image_file.h"
#include "render/scene/camera.h"
#include "render/scene/scene_data.h"
#include "render/scene/scene_edit.h"
#include "ui/background_job.h"
#include "ui/persistence_panel.h"
#include "ui/render_worker.h"
#include "ui/scripted_pointer.h"
#include "ui/transfer_function_panel.h"
#include "ui/tree_panel.h"
#include "ui/viewer_loading.h"
#include "ui/viewer_script.h"

namespace topovol {

namespace {

Vec3 rotated(const Vec3& v, const Vec3& axis, double radians) {  // Rodrigues, axis a unit vector
  const double c = std::cos(radians), s = std::sin(radians);
  const double d = dot(v, axis);
  const Vec3 x = cross(axis, v);
  Vec3 out;
  for (int a = 0; a < 3; ++a) out[a] = v[a] * c + x[a] * s + axis[a] * d * (1 - c);
  return out;
}

// Turns the eye about the target: `azimuth` about the up axis, `elevation` about the camera's
// right axis (kept away from the poles).
void orbit(Camera& c, double azimuthDegrees, double elevationDegrees) {
  Vec3 offset = sub(c.eye, c.target);
  const Vec3 up = normalized(c.up);
  offset = rotated(offset, up, azimuthDegrees * std::numbers::pi / 180);
  const Vec3 right = normalized(cross(up, offset));
  const Vec3 raised = rotated(offset, right, elevationDegrees * std::numbers::pi / 180);
  const Vec3 dir = normalized(raised);
  if (std::abs(dot(dir, up)) < 0.98) offset = raised;
  for (int a = 0; a < 3; ++a) c.eye[a] = c.target[a] + offset[a];
}

// Moves the eye towards or away from the target, no farther out than scene files allow.
void zoom(Camera& c, double factor) {
  Camera zoomed = c;
  for (int a = 0; a < 3; ++a) zoomed.eye[a] = c.target[a] + (c.eye[a] - c.target[a]) * factor;
  for (double x : zoomed.eye)
    if (!(std::abs(x) <= kMaxCameraCoordinate)) return;
  if (zoomed.eye != c.target) c = zoomed;
}

std::vector<uint8_t> readWindow(int width, int height) {
  std::vector<uint8_t> pixels(size_t(width) * height * 3), flipped(pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
  const size_t row = size_t(width) * 3;
  for (int y = 0; y < height; ++y) std::copy_n(&pixels[size_t(height - 1 - y) * row], row, &flipped[size_t(y) * row]);
  return flipped;
}

struct Viewer {
  Scene scene;
  SceneData data;  // its segmentation is moved into `segmentation`
  std::shared_ptr<const Segmentation> segmentation;
  std::vector<int64_t> histograms;
  std::unique_ptr<RenderWorker> worker;     // exists once a scene is loaded
  std::shared_ptr<const Frame> shownFrame;  // the latest from the worker
  const Frame& frame() const {
    static const Frame none;
    return shownFrame ? *shownFrame : none;
  }
  GLuint texture = 0;
  int textureWidth = 0, textureHeight = 0;
  int width = 1280, height = 720;  // of the window's framebuffer
  std::vector<std::string> dataDirs;
  std::vector<ScriptStep> script;
  size_t step = 0;
  bool quit = false;
  int status = 0;                               // the exit status: 2 once something failed in scripted mode
  uint64_t sceneNumber = 0;                     // of the last change handed to the worker
  std::string sessionPath, imagePath, message;  // where the buttons save, and what they said

  // Background work: opening a scene or volume, another tree, another threshold.
  BackgroundJob<Loaded> loadJob;
  std::shared_ptr<Progress> jobProgress = std::make_shared<Progress>();  // of loadJob or treeJob
  std::string loadingPath, loadError;
  std::array<char, 1024> openField{};
  BackgroundJob<std::pair<Topology, Segmented>> treeJob;
  BackgroundJob<Segmented> segmentJob;
  std::optional<double> pendingThreshold;  // asked for while segmentJob ran

  ScriptedPointer pointer;   // the script's mouse
  bool panelsDrawn = false;  // since the scene was opened: scripted clicks need their layout

  PersistencePanel persistence;
  TreePanel tree;
  TransferFunctionPanel transferFunctions;
  std::vector<uint32_t> selection;                      // segments picked in the tree widget; empty: no filter
  std::vector<uint32_t> histogramSegments{UINT32_MAX};  // whose values `histogram` counts
  std::vector<float> histogram;

  // Responsiveness figures: UI frame times, and per change the time until its first image.
  using Clock = std::chrono::steady_clock;
  struct Change {
    Clock::time_point at;
    bool cameraMove = false;
  };
  std::vector<double> frameSeconds, firstImageSeconds, afterMoveSeconds;
  std::map<uint64_t, Change> changedAt;
  std::optional<Change> changeOnScreen;  // whose first image this frame shows

  // Called once the frame is swapped to the screen.
  void shown() {
    if (!changeOnScreen) return;
    const double seconds = std::chrono::duration<double>(Clock::now() - changeOnScreen->at).count();
    (changeOnScreen->cameraMove ? afterMoveSeconds : firstImageSeconds).push_back(seconds);
    changeOnScreen.reset();
  }

  bool loaded() const { return worker != nullptr; }
  bool busy() const { return loadJob.running() || treeJob.running() || segmentJob.running(); }
  size_t segmentCount() const { return segmentation ? segmentation->segments.size() : 0; }

  void fail(const std::string& what) {
    std::cerr << "topovol: error: " << what << "\n";
    if (!script.empty()) status = 2;
  }

  // What is shown: the scene, and with a selection only the selected segments.
  Scene shownScene() const {
    Scene s = scene;
    if (selection.empty()) return s;
    std::vector<char> shown(segmentCount(), 0);
    for (uint32_t id : selection) shown[id] = 1;
    for (uint32_t id : s.hidden) shown[id] = 1;  // listed already
    for (uint32_t id = 0; id < shown.size(); ++id)
      if (!shown[id]) s.hidden.push_back(id);
    return s;
  }

  void changed() { noteChange(worker->update(shownScene())); }
  void moved() { noteChange(worker->update(shownScene()), true); }  // the camera
  void noteChange(uint64_t number, bool cameraMove = false) {
    sceneNumber = number;
    changedAt[number] = {Clock::now(), cameraMove};
  }

  void select(uint32_t id, bool add) {
    if (!add) selection.clear();
    auto at = std::find(selection.begin(), selection.end(), id);
    if (at == selection.end())
      selection.push_back(id);
    else if (add)
      selection.erase(at);
    changed();
  }

  // The render thread rebuilds the renderer the first time exact boundaries are asked for.
  void setBoundary(bool exact) {
    scene.render.boundary = exact ? RenderSettings::Boundary::Exact : RenderSettings::Boundary::Voxel;
    changed();
  }

  void setHidden(uint32_t id, bool hidden) {
    auto& h = scene.hidden;
    h.erase(std::remove(h.begin(), h.end(), id), h.end());
    if (hidden) h.push_back(id);
    changed();
  }

  // Opens a scene file or a volume file in the background; the current session stays until the
  // new one is ready, and stays if it fails.
  void open(const std::string& path) {
    if (loadJob.running() || treeJob.running()) return;
    loadingPath = path;
    std::snprintf(openField.data(), openField.size(), "%s", path.c_str());
    loadError.clear();
    jobProgress = std::make_shared<Progress>();
    loadJob.start([path, dirs = dataDirs, progress = jobProgress] { return loadForViewing(path, dirs, *progress); });
  }

  void pollLoad() {
    if (segmentJob.running()) return;  // it reads the current volume: let it finish first
    std::optional<Loaded> l;
    try {
      l = loadJob.take();
    } catch (const std::exception& e) {
      loadError = e.what();
      fail(loadError);
    }
    if (!l) return;
    worker.reset();  // it renders the old volume
    panelsDrawn = false;
    scene = std::move(l->scene);
    scene.render.width = width;
    scene.render.height = height;
    data = std::move(l->data);
    persistence.reset();
    selection.clear();
    transferFunctions = {};
    takeSegmentation(std::move(l->segmented), false);
    shownFrame.reset();
    changedAt.clear();
    worker = std::make_unique<RenderWorker>(data.volume, segmentation, scene, [] { glfwPostEmptyEvent(); });
    const std::string stem = loadingPath.substr(0, loadingPath.rfind('.'));
    sessionPath = stem + ".session.json";
    imagePath = stem + ".view.png";
  }

  // A new persistence threshold (a fraction of the value range): re-simplified in the background
  // from the hierarchy computed once, without recomputing the tree.
  void setThreshold(double fraction) {
    scene.persistence = std::clamp(fraction, 0.0, 1.0);
    scene.relative = true;
    if (segmentJob.running()) {
      pendingThreshold = scene.persistence;  // the latest wins
      return;
    }
    segmentJob.start([this, f = scene.persistence] { return segmentAt(data.volume, data.topology, f); });
  }

  void pollSegmentation() {
    std::optional<Segmented> s;
    try {
      s = segmentJob.take();
    } catch (const std::exception& e) {
      fail(e.what());
      message = e.what();
    }
    if (s) takeSegmentation(std::move(*s), true);
    if (!segmentJob.running() && pendingThreshold) {
      const double f = *pendingThreshold;
      pendingThreshold.reset();
      setThreshold(f);
    }
  }

  // Shows a new segmentation: ids in the scene that no longer exist are dropped, the selection
  // cleared; with `rebuild` the render thread rebuilds the segment volume.
  void takeSegmentation(Segmented s, bool rebuild) {
    segmentation = std::move(s.segmentation);
    histograms = std::move(s.histograms);
    const uint32_t count = uint32_t(segmentCount());
    auto gone = [&](uint32_t id) { return id >= count; };
    std::erase_if(scene.hidden, gone);
    for (SegmentGroup& g : scene.groups) std::erase_if(g.segments, gone);
    selection.clear();
    histogramSegments = {UINT32_MAX};
    tree.layout(data.topology.tree, *segmentation, data.topology.valueRange);
    if (rebuild) noteChange(worker->rebuild(segmentation, shownScene()));
  }

  // Another tree type: computed in the background (seconds on 256^3) while the window goes on
  // showing the current one.
  void setTree(TreeType type, MeshConvention mesh) {
    if ((type == scene.tree && mesh == scene.mesh) || busy()) return;
    scene.tree = type;
    scene.mesh = mesh;
    jobProgress = std::make_shared<Progress>();
    treeJob.start([this, type, mesh, f = scene.persistence, progress = jobProgress] {
      Topology t = computeTopology(data.volume, type, mesh, *progress);
      Segmented s = segmentAt(data.volume, t, f);
      return std::pair{std::move(t), std::move(s)};
    });
  }

  void pollTree() {
    if (segmentJob.running()) return;
    std::optional<std::pair<Topology, Segmented>> t;
    try {
      t = treeJob.take();
    } catch (const std::exception& e) {
      scene.tree = data.topology.type;
      scene.mesh = data.topology.mesh;
      message = e.what();
      fail(message);
    }
    if (!t) return;
    data.topology = std::move(t->first);
    persistence.reset();
    takeSegmentation(std::move(t->second), true);
  }

  void uploadLatest() {
    if (!worker) return;
    std::shared_ptr<const Frame> latest = worker->latest(frame().version);
    if (!latest) return;
    shownFrame = std::move(latest);
    const Frame& frame = *shownFrame;
    if (auto c = changedAt.find(frame.scene); c != changedAt.end()) {
      changeOnScreen = c->second;
      changedAt.erase(changedAt.begin(), std::next(c));  // older changes were superseded
    }
    const std::vector<uint8_t>& pixels = frame.srgb;
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (frame.image.width != textureWidth || frame.image.height != textureHeight) {  // allocate once per size
      textureWidth = frame.image.width;
      textureHeight = frame.image.height;
      glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, textureWidth, textureHeight, 0, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
    } else {
      glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, textureWidth, textureHeight, GL_RGB, GL_UNSIGNED_BYTE, pixels.data());
    }
  }

  void mouse(const ImGuiIO& io) {
    if (io.WantCaptureMouse || !loaded() || !scene.camera) return;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      orbit(*scene.camera, -0.3 * io.MouseDelta.x, 0.3 * io.MouseDelta.y);
      moved();
    }
    if (io.MouseWheel != 0) {
      zoom(*scene.camera, std::pow(0.9, io.MouseWheel));
      moved();
    }
  }

  void panels() {
    scenePanel();
    if (!loaded()) return;
    ImGui::SetNextWindowPos(ImVec2(10, 190), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 160), ImGuiCond_FirstUseEver);
    ImGui::Begin("Segments");
    const auto& segments = segmentation->segments;
    for (uint32_t id = 0; id < segments.size() && id < 256; ++id) {
      bool shown = std::find(scene.hidden.begin(), scene.hidden.end(), id) == scene.hidden.end();
      const std::string label =
          "segment " + std::to_string(id) + " (" + std::to_string(segments[id].stats.voxelCount) + " voxels)";
      if (ImGui::Checkbox(label.c_str(), &shown)) setHidden(id, !shown);
    }
    ImGui::End();
    persistencePanel();
    treePanel();
    transferFunctionPanel();
    panelsDrawn = true;
  }

  // Render settings, saving, and opening another scene or volume.
  void scenePanel() {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 170), ImGuiCond_FirstUseEver);
    ImGui::Begin("Render");
    ImGui::SetNextItemWidth(240);
    ImGui::InputText("##open", openField.data(), openField.size());
    ImGui::SameLine();
    ImGui::BeginDisabled(loadJob.running() || treeJob.running());
    if (ImGui::Button("open")) open(openField.data());
    ImGui::EndDisabled();
    if (loadJob.running() || treeJob.running()) {
      // The stage and its share done (sweeps and the like; 0 where a stage does not count).
      const Progress::Snapshot s = jobProgress->snapshot();
      const float fraction = s.total > 0 ? std::clamp(float(s.done) / float(s.total), 0.0f, 1.0f) : 0.0f;
      ImGui::ProgressBar(fraction, ImVec2(-1, 0), progressText(s).c_str());
    }
    if (!loadError.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.4f, 0.3f, 1));
      ImGui::TextWrapped("%s", loadError.c_str());
      ImGui::PopStyleColor();
    }
    if (!loaded()) {
      if (!loadJob.running() && loadError.empty()) ImGui::TextUnformatted("open a scene (.json) or a volume file");
      ImGui::End();
      return;
    }
    ImGui::Text("passes %d / %d, %.1f ms per pass", frame().passes, scene.render.passes, frame().msPerPass);
    float stepSize = float(scene.render.step);
    if (ImGui::SliderFloat("step (voxels)", &stepSize, 0.1f, 4.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) {
      scene.render.step = stepSize;
      changed();
    }
    if (ImGui::Checkbox("shading", &scene.render.shading)) changed();
    bool exact = scene.render.boundary == RenderSettings::Boundary::Exact;
    if (ImGui::Checkbox("exact boundaries", &exact)) setBoundary(exact);
    ImGui::SameLine();
    std::array<float, 3> background{float(scene.render.background[0]), float(scene.render.background[1]),
                                    float(scene.render.background[2])};
    if (ImGui::ColorEdit3("background", background.data(), ImGuiColorEditFlags_NoInputs)) {
      for (int c = 0; c < 3; ++c) scene.render.background[c] = background[c];
      changed();
    }
    if (!frame().error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", frame().error.c_str());
    if (ImGui::Button("save scene")) saveTo(sessionPath, [&] { saveScene(shownScene(), sessionPath); });
    ImGui::SameLine();
    if (ImGui::Button("save image")) saveTo(imagePath, [&] { writeImage(frame().image, imagePath); });
    if (!message.empty()) ImGui::TextUnformatted(message.c_str());
    ImGui::End();
  }

  // Writes a file from a button: a failure is shown in the panel, the session goes on.
  template <class F> void saveTo(const std::string& path, F&& write) {
    try {
      write();
      message = "wrote " + path;
    } catch (const std::exception& e) {
      message = e.what();
    }
  }

  void persistencePanel() {
    ImGui::SetNextWindowPos(ImVec2(10, 360), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 350), ImGuiCond_FirstUseEver);
    ImGui::Begin("Persistence");
    char busyText[96] = "";
    if (treeJob.running())
      std::snprintf(busyText, sizeof busyText, "computing the tree... %.1f s", treeJob.seconds());
    else if (segmentJob.running())
      std::snprintf(busyText, sizeof busyText, "simplifying...");
    const PersistenceChoice c = persistence.draw(data.topology, scene.tree, scene.mesh, scene.persistence,
                                                 segmentCount(), busyText[0] ? busyText : nullptr);
    if (c.tree || c.mesh) setTree(c.tree.value_or(scene.tree), c.mesh.value_or(scene.mesh));
    if (c.threshold) setThreshold(*c.threshold);
    ImGui::End();
  }

  void treePanel() {
    ImGui::SetNextWindowPos(ImVec2(float(width) - 370, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 290), ImGuiCond_FirstUseEver);
    ImGui::Begin("Tree");
    if (const std::optional<TreeClick> click = tree.draw(data.topology.tree, *segmentation, selection))
      select(click->segment, click->add);
    if (ImGui::Button("clear selection") && !selection.empty()) {
      selection.clear();
      changed();
    }
    ImGui::SameLine();
    ImGui::Text("%zu selected (ctrl-click adds)", selection.size());
    ImGui::End();
  }

  // The histogram under the editor counts the selected segments, or without a selection those of
  // the transfer function edited.
  void updateHistogram() {
    std::vector<uint32_t> ids = selection;
    if (ids.empty()) ids = segmentsOfGroup(scene, transferFunctions.editing, segmentCount());
    if (ids == histogramSegments) return;
    histogramSegments = ids;
    std::vector<double> counts(kHistogramBins, 0);
    for (uint32_t id : ids)
      for (int b = 0; b < kHistogramBins; ++b)
        counts[size_t(b)] += double(histograms[size_t(id) * kHistogramBins + size_t(b)]);
    const double top = std::log1p(*std::max_element(counts.begin(), counts.end()));
    histogram.resize(kHistogramBins);
    for (int b = 0; b < kHistogramBins; ++b)
      histogram[size_t(b)] = top > 0 ? float(std::log1p(counts[size_t(b)]) / top) : 0;
  }

  void transferFunctionPanel() {
    ImGui::SetNextWindowPos(ImVec2(float(width) - 370, 310), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 400), ImGuiCond_FirstUseEver);
    ImGui::Begin("Transfer functions");
    updateHistogram();
    TransferFunctionPanel::View view;
    view.valueRange = data.topology.valueRange;
    view.histogram = histogram;
    view.histogramOf = std::to_string(histogramSegments.size()) +
                       (selection.empty() ? " segments of this function" : " selected segments");
    view.selection = &selection;
    view.segmentCount = segmentCount();
    if (transferFunctions.draw(scene, view)) changed();
    ImGui::End();
  }

  uint32_t segmentArgument(const std::string& argument) const {
    const auto id = std::stoul(argument);
    if (id >= segmentCount()) throw InputError("script: segment " + argument + " does not exist");
    return uint32_t(id);
  }

  // Runs the script's steps that can run now; a screenshot is taken after this frame is drawn.
  std::string runScript() {
    while (step < script.size()) {
      const ScriptStep& s = script[step];
      if (busy() || pointer.busy() || (loaded() && !panelsDrawn)) return "";  // every step waits for the work before it
      if (s.verb == "screenshot") {
        ++step;
        return s.argument;
      }
      if (s.verb == "quit") {
        quit = true;
        return "";
      }
      if (s.verb == "open") {
        open(s.argument);
      } else if (!loaded()) {
        throw InputError("script: " + s.verb + ": no scene is open" +
                         (loadError.empty() ? "" : " (" + loadError + ")"));
      } else if (!runSceneStep(s)) {
        return "";  // waiting
      }
      ++step;
    }
    return "";
  }

  // A step on the open scene; false while it waits.
  bool runSceneStep(const ScriptStep& s) {
    std::istringstream words(s.argument);
    if (s.verb == "tree") {
      TreeType type;
      parseTreeType(s.argument, type);
      setTree(type, scene.mesh);
    } else if (s.verb == "mesh") {
      MeshConvention mesh;
      parseMeshConvention(s.argument, mesh);
      setTree(scene.tree, mesh);
    } else if (s.verb == "wait-passes") {
      // Refinement stops at the scene's pass count, so the image waited for is exactly N passes.
      const int passes = std::max(1, std::stoi(s.argument));
      if (scene.render.passes != passes) {
        scene.render.passes = passes;
        changed();
      }
      return frame().scene == sceneNumber && frame().passes >= passes;
    } else if (s.verb == "threshold") {
      setThreshold(std::stod(s.argument));
    } else if (s.verb == "orbit") {
      orbit(*scene.camera, std::stod(s.argument), 0);
      moved();
    } else if (s.verb == "hide" || s.verb == "show") {
      setHidden(segmentArgument(s.argument), s.verb == "hide");
    } else if (s.verb == "save-image") {
      writeImage(frame().image, s.argument);
    } else if (s.verb == "save-scene") {
      saveScene(shownScene(), s.argument);
    } else if (s.verb == "select" || s.verb == "select-add") {
      select(segmentArgument(s.argument), s.verb == "select-add");
    } else if (s.verb == "clear-selection") {
      selection.clear();
      changed();
    } else if (s.verb == "function") {  // edit the group of that name, made if there is none
      auto g = std::find_if(scene.groups.begin(), scene.groups.end(),
                            [&](const SegmentGroup& x) { return x.name == s.argument; });
      transferFunctions.editing = s.argument == "default"   ? GroupId()
                                  : g != scene.groups.end() ? GroupId::group(size_t(g - scene.groups.begin()))
                                                            : addGroup(scene, s.argument);
      changed();
    } else if (s.verb == "assign") {
      assignSegments(scene, transferFunctions.editing, {segmentArgument(s.argument)});
      changed();
    } else if (s.verb == "colormap") {
      if (!setColorMap(transferFunctions.edited(scene), s.argument, data.topology.valueRange[0],
                       data.topology.valueRange[1]))
        throw InputError("script: unknown colour map '" + s.argument + "'");
      changed();
    } else if (s.verb == "opacity-axis") {
      transferFunctions.axisTop = std::clamp(std::stof(s.argument), 1e-3f, 1.0f);
    } else if (s.verb == "boundary") {
      setBoundary(s.argument == "exact");
    } else if (s.verb == "drag") {
      double dx, dy;
      words >> dx >> dy;
      const std::array<float, 2> centre{float(width) / 2, float(height) / 2};
      pointer.drag([centre] { return centre; },
                   [=] {
                     return std::array<float, 2>{centre[0] + float(dx), centre[1] + float(dy)};
                   });
    } else if (s.verb == "tf-click" || s.verb == "tf-right-click") {
      double value, opacity;
      words >> value >> opacity;
      pointer.click([this, value, opacity] { return transferFunctions.screenAt(value, opacity); },
                    s.verb == "tf-right-click", false);
    } else if (s.verb == "tf-drag") {
      double v0, a0, v1, a1;
      words >> v0 >> a0 >> v1 >> a1;
      pointer.drag([this, v0, a0] { return transferFunctions.screenAt(v0, a0); },
                   [this, v1, a1] { return transferFunctions.screenAt(v1, a1); });
    } else if (s.verb == "tree-click" || s.verb == "tree-ctrl-click") {
      const Segment segment = segmentation->segments[segmentArgument(s.argument)];
      if (!tree.arcMiddle(segment)) throw InputError("script: " + s.verb + ": segment " + s.argument + " is not drawn");
      pointer.click(
          [this, segment] {
            return tree.arcMiddle(segment).value_or(std::array<float, 2>{0, 0});
          },
          false, s.verb == "tree-ctrl-click");
    } else if (s.verb == "opacity") {
      double value, opacity;
      words >> value >> opacity;
      addOpacityPoint(transferFunctions.edited(scene), value, opacity);
      changed();
    }
    return true;
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[size_t(p * double(v.size() - 1))];
}

void printStats(const Viewer& v) {
  const double medianFrame = percentile(v.frameSeconds, 0.5), slowFrame = percentile(v.frameSeconds, 0.95);
  std::printf("stats     %zu frames: median %.1f fps, 95th-percentile frame %.1f ms (%.1f fps)\n",
              v.frameSeconds.size(), medianFrame > 0 ? 1 / medianFrame : 0, 1e3 * slowFrame,
              slowFrame > 0 ? 1 / slowFrame : 0);
  auto latency = [](const char* what, const std::vector<double>& s) {
    std::printf("stats     first image on screen after %s: median %.1f ms, max %.1f ms over %zu\n", what,
                1e3 * percentile(s, 0.5), 1e3 * percentile(s, 1.0), s.size());
  };
  latency("a camera move", v.afterMoveSeconds);
  latency("another change", v.firstImageSeconds);
}

struct Glfw {
  Glfw() {
    if (!glfwInit()) throw InputError("no display: cannot open a window (run under X, or xvfb-run)");
  }
  ~Glfw() { glfwTerminate(); }
};

}  // namespace

int runViewer(const ViewerOptions& o) {
  Viewer v;
  if (!o.scriptPath.empty()) v.script = readViewerScript(o.scriptPath);
  v.dataDirs = dataSearchPath(o.dataDir);
  Glfw glfw;
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GL_TRUE);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "TopoVol", nullptr, nullptr);
  if (!window) throw InputError("cannot open an OpenGL 3.3 window");
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;  // the same layout every run (scripts compare screenshots)
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  glGenTextures(1, &v.texture);
  glBindTexture(GL_TEXTURE_2D, v.texture);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);

  glfwGetFramebufferSize(window, &v.width, &v.height);
  if (!o.path.empty()) v.open(o.path);  // in the background: the window is up at once

  auto last = Viewer::Clock::now();
  int liveFrames = 0;  // frames still to draw at full rate after the last input
  while (!glfwWindowShouldClose(window) && !v.quit && interruptSignal() == 0) {
    // While something moves (input, background work, a script) at most 60 frames a second, the
    // rest of the CPU rendering: wait what is left of 1/60 s. Idle, wait for an event: a new image
    // from the render thread posts one, so the CPU goes to the passes, not to redrawing.
    const bool live = liveFrames > 0 || v.busy() || v.step < v.script.size();
    const double drawn = std::chrono::duration<double>(Viewer::Clock::now() - last).count();
    glfwWaitEventsTimeout(live ? std::max(1e-3, 1.0 / 60 - drawn) : 0.5);
    const auto now = Viewer::Clock::now();
    if (live) v.frameSeconds.push_back(std::chrono::duration<double>(now - last).count());
    last = now;
    v.pollLoad();
    v.pollTree();
    v.pollSegmentation();
    v.uploadLatest();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    v.pointer.feed(ImGui::GetIO());
    ImGui::NewFrame();
    const ImGuiIO& io = ImGui::GetIO();
    v.mouse(io);
    const bool input = io.MouseDelta.x != 0 || io.MouseDelta.y != 0 || io.MouseWheel != 0 || io.WantTextInput ||
                       ImGui::IsAnyMouseDown() || !io.InputQueueCharacters.empty();
    liveFrames = input ? 10 : std::max(0, liveFrames - 1);  // a few more for ImGui to settle
    std::string screenshot;
    try {
      screenshot = v.runScript();
    } catch (const std::exception& e) {
      v.fail(e.what());
      v.quit = true;
    }
    if (v.textureWidth > 0)
      ImGui::GetBackgroundDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(v.texture)),
                                               ImVec2(0, 0), ImVec2(float(v.width), float(v.height)));
    v.panels();
    ImGui::Render();
    glViewport(0, 0, v.width, v.height);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!screenshot.empty()) writeSrgbBytes(v.width, v.height, readWindow(v.width, v.height), screenshot);
    glfwSwapBuffers(window);
    v.shown();
  }
  v.jobProgress->cancel();  // a tree still being computed stops at its next check
  v.worker.reset();
  if (o.stats) printStats(v);
  glDeleteTextures(1, &v.texture);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  return interruptSignal() != 0 ? 128 + interruptSignal() : v.status;
}

}  // namespace topovol
