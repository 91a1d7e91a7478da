// The window: GLFW and OpenGL show the CPU image (as an ImGui background image) and Dear ImGui's
// panels; the RenderWorker renders on its own thread.
#include "ui/viewer.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <cfloat>
#include <future>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <numbers>

#define GL_GLEXT_PROTOTYPES
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include "render/camera.h"
#include "render/image_file.h"
#include "render/scene_data.h"
#include "ui/render_worker.h"
#include "ui/viewer_script.h"

namespace topovol {

namespace {

Vec3 rotated(const Vec3& v, const Vec3& axis, double radians) {  // Rodrigues, axis a unit vector
  const double c = std::cos(radians), s = std::sin(radians);
  const double d = v[0] * axis[0] + v[1] * axis[1] + v[2] * axis[2];
  const Vec3 x{axis[1] * v[2] - axis[2] * v[1], axis[2] * v[0] - axis[0] * v[2], axis[0] * v[1] - axis[1] * v[0]};
  Vec3 out;
  for (int a = 0; a < 3; ++a) out[a] = v[a] * c + x[a] * s + axis[a] * d * (1 - c);
  return out;
}

Vec3 unit(const Vec3& v) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return {v[0] / n, v[1] / n, v[2] / n};
}

// Turns the eye about the target: `azimuth` about the up axis, `elevation` about the camera's
// right axis (kept away from the poles).
void orbit(Camera& c, double azimuthDegrees, double elevationDegrees) {
  Vec3 offset{c.eye[0] - c.target[0], c.eye[1] - c.target[1], c.eye[2] - c.target[2]};
  const Vec3 up = unit(c.up);
  offset = rotated(offset, up, azimuthDegrees * std::numbers::pi / 180);
  const Vec3 right = unit({up[1] * offset[2] - up[2] * offset[1], up[2] * offset[0] - up[0] * offset[2],
                           up[0] * offset[1] - up[1] * offset[0]});
  const Vec3 raised = rotated(offset, right, elevationDegrees * std::numbers::pi / 180);
  const Vec3 dir = unit(raised);
  if (std::abs(dir[0] * up[0] + dir[1] * up[1] + dir[2] * up[2]) < 0.98) offset = raised;
  for (int a = 0; a < 3; ++a) c.eye[a] = c.target[a] + offset[a];
}

void zoom(Camera& c, double factor) {
  for (int a = 0; a < 3; ++a) c.eye[a] = c.target[a] + (c.eye[a] - c.target[a]) * factor;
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
  SceneData data;
  std::unique_ptr<RenderWorker> worker;
  Frame frame;
  GLuint texture = 0;
  int textureWidth = 0, textureHeight = 0;
  std::vector<ScriptStep> script;
  size_t step = 0;
  bool quit = false;
  uint64_t sceneNumber = 0;  // of the last change handed to the worker
  static constexpr int kCurveSamples = 200;
  std::vector<float> curve;  // the persistence curve, sampled for the plot
  std::string sessionPath, imagePath, message;  // where the buttons save, and what they said
  std::future<Topology> topologyJob;  // a tree being computed in the background
  int windowWidth = 1280;
  static constexpr int kDiagramPairs = 4000;
  std::vector<std::pair<float, float>> diagramPoints;  // birth, death as fractions of the range

  // Responsiveness figures: UI frame times, and per change the time until its first image.
  using Clock = std::chrono::steady_clock;
  std::vector<double> frameSeconds, firstImageSeconds;
  std::map<uint64_t, Clock::time_point> changedAt;

  std::vector<uint32_t> selection;  // segments picked in the tree widget; empty: no filter

  // What is shown: the scene, and with a selection only the selected segments.
  Scene shownScene() const {
    Scene s = scene;
    if (selection.empty()) return s;
    std::vector<char> shown(data.segmentation.segments.size(), 0);
    for (uint32_t id : selection) shown[id] = 1;
    for (uint32_t id : s.hidden) shown[id] = 1;  // listed already
    for (uint32_t id = 0; id < shown.size(); ++id)
      if (!shown[id]) s.hidden.push_back(id);
    return s;
  }

  void changed() { noteChange(worker->update(shownScene())); }

  void select(uint32_t id, bool add) {
    if (!add) selection.clear();
    auto at = std::find(selection.begin(), selection.end(), id);
    if (at == selection.end()) selection.push_back(id);
    else if (add) selection.erase(at);
    changed();
  }
  void noteChange(uint64_t number) {
    sceneNumber = number;
    changedAt[number] = Clock::now();
  }

  // A new persistence threshold (a fraction of the value range): re-simplified from the
  // hierarchy computed once, without recomputing the tree; ids in the scene that no longer exist
  // are dropped. The render thread rebuilds the segment volume.
  void setThreshold(double fraction) {
    scene.persistence = std::clamp(fraction, 0.0, 1.0);
    scene.relative = true;
    const Topology& t = data.topology;
    auto segmentation = std::make_shared<Segmentation>(
        segmentAtThreshold(t.tree, t.hierarchy, absoluteThreshold(t, scene.persistence), true));
    const auto count = uint32_t(segmentation->segments.size());
    auto exists = [&](uint32_t id) { return id < count; };
    std::erase_if(scene.hidden, [&](uint32_t id) { return !exists(id); });
    for (SegmentGroup& g : scene.groups) std::erase_if(g.segments, [&](uint32_t id) { return !exists(id); });
    data.segmentation = *segmentation;
    selection.clear();  // ids of another threshold
    layoutTree();
    noteChange(worker->rebuild(segmentation, shownScene()));
  }

  // Another tree type: computed on a thread of its own (seconds on 256^3) while the window goes on
  // showing the current one; poll() takes it when it is done.
  void setTree(TreeType type) {
    if (type == scene.tree || topologyJob.valid()) return;
    scene.tree = type;
    topologyJob = std::async(std::launch::async, [this, type] { return computeTopology(data.volume, type); });
  }

  void pollTopology() {
    if (!topologyJob.valid() || topologyJob.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
    try {
      data.topology = topologyJob.get();
      curve.clear();
      diagramPoints.clear();
      setThreshold(scene.relative ? scene.persistence : 0);
    } catch (const std::exception& e) {
      message = e.what();
    }
  }

  void setHidden(uint32_t id, bool hidden) {
    auto& h = scene.hidden;
    h.erase(std::remove(h.begin(), h.end(), id), h.end());
    if (hidden) h.push_back(id);
    changed();
  }

  void uploadLatest() {
    std::optional<Frame> latest = worker->latest(frame.version);
    if (!latest) return;
    frame = std::move(*latest);
    if (auto c = changedAt.find(frame.scene); c != changedAt.end()) {
      firstImageSeconds.push_back(std::chrono::duration<double>(Clock::now() - c->second).count());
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
    if (io.WantCaptureMouse || !scene.camera) return;
    if (ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
      orbit(*scene.camera, -0.3 * io.MouseDelta.x, 0.3 * io.MouseDelta.y);
      changed();
    }
    if (io.MouseWheel != 0) {
      zoom(*scene.camera, std::pow(0.9, io.MouseWheel));
      changed();
    }
  }

  void panels() {
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 130), ImGuiCond_FirstUseEver);
    ImGui::Begin("Render");
    ImGui::Text("passes %d / %d, %.1f ms per pass", frame.passes, scene.render.passes, frame.msPerPass);
    float step = float(scene.render.step);
    if (ImGui::SliderFloat("step (voxels)", &step, 0.1f, 4.0f, "%.2f", ImGuiSliderFlags_Logarithmic)) {
      scene.render.step = step;
      changed();
    }
    if (ImGui::Checkbox("shading", &scene.render.shading)) changed();
    if (!frame.error.empty()) ImGui::TextColored(ImVec4(1, 0.4f, 0.3f, 1), "%s", frame.error.c_str());
    if (ImGui::Button("save scene")) saveTo(sessionPath, [&] { saveScene(shownScene(), sessionPath); });
    ImGui::SameLine();
    if (ImGui::Button("save image")) saveTo(imagePath, [&] { writeImage(frame.image, imagePath); });
    if (!message.empty()) ImGui::TextUnformatted(message.c_str());
    ImGui::End();

    persistencePanel();
    treePanel();

    ImGui::SetNextWindowPos(ImVec2(10, 150), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 200), ImGuiCond_FirstUseEver);
    ImGui::Begin("Segments");
    const auto& segments = data.segmentation.segments;
    for (uint32_t id = 0; id < segments.size() && id < 256; ++id) {
      bool shown = std::find(scene.hidden.begin(), scene.hidden.end(), id) == scene.hidden.end();
      const std::string label = "segment " + std::to_string(id) + " (" + std::to_string(segments[id].stats.voxelCount) +
                                " voxels)";
      if (ImGui::Checkbox(label.c_str(), &shown)) setHidden(id, !shown);
    }
    ImGui::End();
  }

  // The simplified tree as a node-link diagram: nodes at their values (y) and at a layout position
  // (x: leaves in depth-first order from the lowest node, inner nodes at the mean of theirs), one
  // line per segment. Recomputed with the segmentation.
  std::vector<std::array<float, 2>> nodeAt;  // by tree node index (x, y in [0, 1]); -1: not drawn
  static constexpr size_t kMostDrawn = 3000, kMostLabelled = 40;

  void layoutTree() {
    const auto& segments = data.segmentation.segments;
    const auto& nodes = data.topology.tree.nodes;
    nodeAt.assign(nodes.size(), {-1, -1});
    if (segments.empty() || segments.size() > kMostDrawn) return;
    std::vector<std::vector<uint32_t>> arcsOf(nodes.size());
    for (uint32_t s = 0; s < segments.size(); ++s) {
      arcsOf[segments[s].lowerNode].push_back(s);
      arcsOf[segments[s].upperNode].push_back(s);
    }
    int32_t root = segments[0].lowerNode;
    for (const Segment& s : segments)
      if (nodes[s.lowerNode].rank < nodes[root].rank) root = s.lowerNode;
    // Iterative depth-first search: leaves get consecutive x; parents the mean of their children.
    std::vector<char> seen(nodes.size(), 0);
    std::vector<std::pair<int32_t, size_t>> stack{{root, 0}};
    std::vector<double> sum(nodes.size(), 0);
    std::vector<int> children(nodes.size(), 0);
    int leaves = 0;
    seen[root] = 1;
    while (!stack.empty()) {
      auto& [node, next] = stack.back();
      if (next < arcsOf[node].size()) {
        const Segment& s = segments[arcsOf[node][next++]];
        const int32_t other = s.lowerNode == node ? s.upperNode : s.lowerNode;
        if (!seen[other]) {
          seen[other] = 1;
          stack.push_back({other, 0});
        }
        continue;
      }
      const int32_t done = node;
      stack.pop_back();
      nodeAt[done][0] = children[done] ? float(sum[done] / children[done]) : float(leaves++);
      if (!stack.empty()) {
        sum[stack.back().first] += nodeAt[done][0];
        ++children[stack.back().first];
      }
    }
    const auto& range = data.topology.valueRange;
    const double span = std::max(range[1] - range[0], 1e-300);
    for (size_t n = 0; n < nodes.size(); ++n)
      if (seen[n]) nodeAt[n] = {leaves > 1 ? nodeAt[n][0] / float(leaves - 1) : 0.5f, float((nodes[n].value - range[0]) / span)};
  }

  void treePanel() {
    ImGui::SetNextWindowPos(ImVec2(float(windowWidth) - 370, 10), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 300), ImGuiCond_FirstUseEver);
    ImGui::Begin("Tree");
    const auto& segments = data.segmentation.segments;
    if (nodeAt.empty()) layoutTree();
    if (segments.size() > kMostDrawn) {
      ImGui::TextWrapped("%zu segments: too many to draw; raise the threshold.", segments.size());
      ImGui::End();
      return;
    }
    const ImVec2 o = ImGui::GetCursorScreenPos(), size(340, 220);
    ImGui::InvisibleButton("##tree", size);
    const bool hovered = ImGui::IsItemHovered(), clicked = ImGui::IsItemClicked();
    ImDrawList* draw = ImGui::GetWindowDrawList();
    auto at = [&](int32_t node) {
      return ImVec2(o.x + 8 + nodeAt[node][0] * (size.x - 80), o.y + 8 + (1 - nodeAt[node][1]) * (size.y - 16));  // room for labels
    };
    const ImVec2 mouse = ImGui::GetIO().MousePos;
    int64_t nearest = -1;
    float best = 25;  // squared pixels
    for (uint32_t s = 0; s < segments.size(); ++s) {
      const ImVec2 a = at(segments[s].lowerNode), b = at(segments[s].upperNode);
      const float dx = b.x - a.x, dy = b.y - a.y, len = dx * dx + dy * dy;
      const float t = len > 0 ? std::clamp(((mouse.x - a.x) * dx + (mouse.y - a.y) * dy) / len, 0.0f, 1.0f) : 0;
      const float ex = a.x + t * dx - mouse.x, ey = a.y + t * dy - mouse.y;
      if (hovered && ex * ex + ey * ey < best) best = ex * ex + ey * ey, nearest = s;
    }
    for (uint32_t s = 0; s < segments.size(); ++s) {
      const bool picked = std::find(selection.begin(), selection.end(), s) != selection.end();
      const ImU32 colour = picked ? IM_COL32(255, 200, 60, 255) : s == nearest ? IM_COL32(255, 255, 255, 255)
                                                                                : IM_COL32(140, 150, 170, 255);
      draw->AddLine(at(segments[s].lowerNode), at(segments[s].upperNode), colour, picked || s == nearest ? 3.0f : 1.5f);
    }
    const auto& nodes = data.topology.tree.nodes;
    for (uint32_t s = 0; s < segments.size(); ++s)
      for (int32_t n : {segments[s].lowerNode, segments[s].upperNode}) {
        draw->AddCircleFilled(at(n), 3, IM_COL32(200, 210, 230, 255));
        if (segments.size() <= kMostLabelled) {  // type and value, as in the simplified tree
          const NodeType type = n == segments[s].lowerNode ? segments[s].lowerType : segments[s].upperType;
          char label[64];
          std::snprintf(label, sizeof label, "%s %g", std::string(nodeTypeName(type)).c_str(), nodes[n].value);
          draw->AddText(ImVec2(at(n).x + 5, at(n).y - 7), IM_COL32(170, 180, 200, 255), label);
        }
      }
    if (nearest >= 0) {
      const Segment& s = segments[nearest];
      ImGui::SetTooltip("segment %lld: %lld voxels, values %g .. %g", (long long)nearest, (long long)s.stats.voxelCount,
                        s.stats.valueMin, s.stats.valueMax);
      if (clicked) select(uint32_t(nearest), ImGui::GetIO().KeyCtrl);
    }
    if (ImGui::Button("clear selection") && !selection.empty()) {
      selection.clear();
      changed();
    }
    ImGui::SameLine();
    ImGui::Text("%zu selected (ctrl-click adds)", selection.size());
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

  // The persistence curve (pairs left above each threshold, log scale) with the threshold on it,
  // and the slider that moves it.
  void persistencePanel() {
    ImGui::SetNextWindowPos(ImVec2(10, 360), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(360, 360), ImGuiCond_FirstUseEver);
    ImGui::Begin("Persistence");
    int tree = int(scene.tree);
    const char* trees[] = {"join", "split", "contour"};
    static_assert(int(TreeType::Join) == 0 && int(TreeType::Split) == 1 && int(TreeType::Contour) == 2);
    if (ImGui::Combo("tree", &tree, trees, 3)) setTree(TreeType(tree));
    if (topologyJob.valid()) ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "computing the %s tree...", trees[tree]);
    if (curve.empty()) {
      const std::vector<CurvePoint> points = persistenceCurve(data.topology.pairs);
      const double range = data.topology.valueRange[1] - data.topology.valueRange[0];
      for (int i = 0; i < kCurveSamples; ++i) {  // pairs with persistence >= each fraction of the range
        const double t = range * i / (kCurveSamples - 1);
        auto p = std::lower_bound(points.begin(), points.end(), t,
                                  [](const CurvePoint& c, double x) { return c.threshold < x; });
        curve.push_back(p == points.end() ? 0.0f : float(std::log10(1.0 + double(p->pairCount))));
      }
    }
    ImGui::PlotLines("##curve", curve.data(), int(curve.size()), 0, "pairs (log10) above the threshold", 0.0f,
                     FLT_MAX, ImVec2(340, 100));
    const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
    const float x = lo.x + float(scene.relative ? scene.persistence : 0) * (hi.x - lo.x);
    ImGui::GetWindowDrawList()->AddLine(ImVec2(x, lo.y), ImVec2(x, hi.y), IM_COL32(255, 200, 60, 255), 2.0f);
    float fraction = float(scene.relative ? scene.persistence : 0);
    if (ImGui::SliderFloat("threshold", &fraction, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic)) setThreshold(fraction);
    ImGui::Text("%zu segments", data.segmentation.segments.size());
    diagram();
    ImGui::End();
  }

  // The persistence diagram: each pair at (birth, death) over the value range, the pairs that
  // survive the threshold above the orange line death = birth + threshold. The most persistent
  // kDiagramPairs pairs are drawn (a noisy field has hundreds of thousands).
  void diagram() {
    const auto& range = data.topology.valueRange;
    const double span = std::max(range[1] - range[0], 1e-300);
    if (diagramPoints.empty()) {
      std::vector<PersistencePair> pairs = data.topology.pairs;
      const size_t n = std::min(pairs.size(), size_t(kDiagramPairs));
      std::partial_sort(pairs.begin(), pairs.begin() + n, pairs.end(),
                        [](const PersistencePair& a, const PersistencePair& b) { return a.persistence() > b.persistence(); });
      for (size_t i = 0; i < n; ++i)
        diagramPoints.push_back({float((pairs[i].birthValue - range[0]) / span), float((pairs[i].deathValue - range[0]) / span)});
    }
    const float size = 160;
    const ImVec2 o = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##diagram", ImVec2(size, size));
    ImDrawList* draw = ImGui::GetWindowDrawList();
    auto at = [&](float x, float y) { return ImVec2(o.x + x * size, o.y + (1 - y) * size); };
    draw->AddRect(o, ImVec2(o.x + size, o.y + size), IM_COL32(120, 120, 130, 255));
    draw->AddLine(at(0, 0), at(1, 1), IM_COL32(120, 120, 130, 255));
    const float t = float(scene.relative ? scene.persistence : 0);
    draw->AddLine(at(0, t), at(1 - t, 1), IM_COL32(255, 200, 60, 255), 2.0f);
    for (const auto& [x, y] : diagramPoints) draw->AddRectFilled(at(x, y), ImVec2(at(x, y).x + 2, at(x, y).y + 2),
                                                                 y - x >= t ? IM_COL32(255, 255, 255, 255) : IM_COL32(110, 110, 120, 255));
  }

  uint32_t segmentArgument(const ScriptStep& s) const {
    const auto id = std::stoul(s.argument);
    if (id >= data.segmentation.segments.size()) throw InputError("script: segment " + s.argument + " does not exist");
    return uint32_t(id);
  }

  // Runs the script's steps that can run now; a screenshot is taken after this frame is drawn.
  std::string runScript() {
    while (step < script.size()) {
      const ScriptStep& s = script[step];
      if (topologyJob.valid()) return "";  // every step waits for a tree being computed
      if (s.verb == "tree") {
        TreeType type;
        if (!parseTreeType(s.argument, type)) throw InputError("script: unknown tree '" + s.argument + "'");
        setTree(type);
      } else if (s.verb == "wait-passes") {
        // Refinement stops at the scene's pass count, so the image waited for is exactly N passes.
        const int passes = std::max(1, std::stoi(s.argument));
        if (scene.render.passes != passes) {
          scene.render.passes = passes;
          changed();
        }
        if (frame.scene != sceneNumber || frame.passes < passes) return "";
      } else if (s.verb == "threshold") {
        setThreshold(std::stod(s.argument));
      } else if (s.verb == "orbit") {
        orbit(*scene.camera, std::stod(s.argument), 0);
        changed();
      } else if (s.verb == "hide" || s.verb == "show") {
        setHidden(segmentArgument(s), s.verb == "hide");
      } else if (s.verb == "save-image") {
        writeImage(frame.image, s.argument);
      } else if (s.verb == "save-scene") {
        saveScene(shownScene(), s.argument);
      } else if (s.verb == "select" || s.verb == "select-add") {
        select(segmentArgument(s), s.verb == "select-add");
      } else if (s.verb == "clear-selection") {
        selection.clear();
        changed();
      } else if (s.verb == "screenshot") {
        ++step;
        return s.argument;
      } else if (s.verb == "quit") {
        quit = true;
        return "";
      }
      ++step;
    }
    return "";
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[size_t(p * double(v.size() - 1))];
}

void printStats(const Viewer& v) {
  const double medianFrame = percentile(v.frameSeconds, 0.5), slowFrame = percentile(v.frameSeconds, 0.95);
  std::printf("stats     %zu frames: median %.1f fps, 95th-percentile frame %.1f ms (%.1f fps); first image after a "
              "change: median %.1f ms, max %.1f ms over %zu changes\n",
              v.frameSeconds.size(), medianFrame > 0 ? 1 / medianFrame : 0, 1e3 * slowFrame,
              slowFrame > 0 ? 1 / slowFrame : 0, 1e3 * percentile(v.firstImageSeconds, 0.5),
              1e3 * percentile(v.firstImageSeconds, 1.0), v.firstImageSeconds.size());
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
  v.scene = loadScene(o.scenePath, dataSearchPath(o.dataDir));
  if (!o.scriptPath.empty()) v.script = readViewerScript(o.scriptPath);
  Glfw glfw;  // before the long work: no display fails at once
  v.data = prepareScene(v.scene);
  if (!v.scene.camera) v.scene.camera = frameVolume(v.data.volume, 30);
  const std::string stem = o.scenePath.substr(0, o.scenePath.rfind('.'));
  v.sessionPath = stem + ".session.json";
  v.imagePath = stem + ".view.png";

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

  int width, height;
  glfwGetFramebufferSize(window, &width, &height);
  v.windowWidth = width;
  v.scene.render.width = width;
  v.scene.render.height = height;
  v.worker = std::make_unique<RenderWorker>(v.data.volume, v.data.segmentation, v.scene);

  int status = 0;
  auto last = Viewer::Clock::now();
  while (!glfwWindowShouldClose(window) && !v.quit) {
    // At most 60 frames a second (the rest of the CPU renders): wait what is left of 1/60 s.
    const double drawn = std::chrono::duration<double>(Viewer::Clock::now() - last).count();
    glfwWaitEventsTimeout(std::max(1e-3, 1.0 / 60 - drawn));
    const auto now = Viewer::Clock::now();
    v.frameSeconds.push_back(std::chrono::duration<double>(now - last).count());
    last = now;
    v.pollTopology();
    v.uploadLatest();
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    v.mouse(ImGui::GetIO());
    std::string screenshot;
    try {
      screenshot = v.runScript();
    } catch (const std::exception& e) {
      std::cerr << "topovol: error: " << e.what() << "\n";
      status = 2;
      v.quit = true;
    }
    ImGui::GetBackgroundDrawList()->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(v.texture)),
                                             ImVec2(0, 0), ImVec2(float(width), float(height)));
    v.panels();
    ImGui::Render();
    glViewport(0, 0, width, height);
    glClearColor(0, 0, 0, 1);
    glClear(GL_COLOR_BUFFER_BIT);
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
    if (!screenshot.empty()) writeSrgbBytes(width, height, readWindow(width, height), screenshot);
    glfwSwapBuffers(window);
  }
  v.worker.reset();
  if (o.stats) printStats(v);
  glDeleteTextures(1, &v.texture);
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  return status;
}

}  // namespace topovol
