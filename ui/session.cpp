// The window's session: edits, background jobs and the render thread, without drawing.
#include "ui/session.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "render/scene/scene.h"

namespace topovol {

Session::Session(std::vector<std::string> dataDirs, std::function<void()> published)
    : dataDirs_(std::move(dataDirs)), published_(std::move(published)) {}

Scene Session::shownScene() const {
  Scene s = scene;
  if (selection.empty()) return s;
  std::vector<char> shown(segmentCount(), 0);
  for (uint32_t id : selection) shown[id] = 1;
  for (uint32_t id : s.hidden) shown[id] = 1;  // listed already
  for (uint32_t id = 0; id < shown.size(); ++id)
    if (!shown[id]) s.hidden.push_back(id);
  return s;
}

void Session::saveSceneTo(const std::string& path) const {
  Scene s = shownScene();
  s.render.width = opened_.width;
  s.render.height = opened_.height;
  s.render.passes = opened_.passes;
  saveScene(s, path, dataDirs_);
}

void Session::fail(const std::string& what) {
  std::cerr << "topovol: error: " << shortMessage(what) << "\n";
  failed = true;
}

void Session::noteChange(uint64_t number, bool cameraMove) {
  sceneNumber_ = number;
  changedAt_[number] = {Clock::now(), cameraMove};
}

void Session::changed() {
  Classification now = classification();
  if (now != carried_) {
    history_.record(now, gesture && lastWasGesture_);
    carried_ = std::move(now);
  }
  lastWasGesture_ = gesture;
  noteChange(worker_->update(shownScene()), false);
}

Classification Session::classification() const {
  Classification c{segmentation, scene.defaultTransferFunction, scene.groups, scene.hidden, selection, editing};
  std::sort(c.hidden.begin(), c.hidden.end());
  std::sort(c.selection.begin(), c.selection.end());
  return c;
}

void Session::apply(const Classification& c) {
  scene.defaultTransferFunction = c.defaultTransferFunction;
  scene.groups = c.groups;
  scene.hidden = c.hidden;
  selection = c.selection;
  editing = c.editing;
  histogramSegments_ = {UINT32_MAX};
}

void Session::restore() {
  CarryReport report;
  carried_ = carry(history_.current(), segmentation, &report);
  apply(carried_);
  if (!report.text().empty()) message = report.text();
}

bool Session::undo() {
  if (!worker_ || !history_.undo()) return false;
  restore();
  noteChange(worker_->update(shownScene()), false);
  return true;
}

bool Session::redo() {
  if (!worker_ || !history_.redo()) return false;
  restore();
  noteChange(worker_->update(shownScene()), false);
  return true;
}
void Session::moved() { noteChange(worker_->update(shownScene()), true); }

void Session::setHidden(uint32_t id, bool hidden) {
  auto& h = scene.hidden;
  h.erase(std::remove(h.begin(), h.end(), id), h.end());
  if (hidden) h.push_back(id);
  changed();
}

void Session::select(uint32_t id, bool add) {
  if (!add) selection.clear();
  auto at = std::find(selection.begin(), selection.end(), id);
  if (at == selection.end())
    selection.push_back(id);
  else if (add)
    selection.erase(at);
  // The editor follows: it edits the function of the segment picked (or of the last one left).
  if (!selection.empty()) editing = segmentGroups(scene, segmentCount())[selection.back()];
  changed();
}

void Session::clearSelection() {
  if (selection.empty()) return;
  selection.clear();
  changed();
}

bool Session::pickAt(double px, double py, bool add) {
  if (!worker_) return false;
  const RenderWorker::Pick pick = worker_->pick(px, py, segmentation.get());
  if (!pick.ready) {
    message = "the renderer is being built: click again once the image shows";
    return false;
  }
  if (pick.segment) {
    select(*pick.segment, add);
    message = "picked segment " + std::to_string(*pick.segment);
  } else if (!add) {
    clearSelection();
    message = "nothing visible there: the selection is cleared";
  }
  return true;
}

void Session::setBoundary(bool exact) {
  scene.render.boundary = exact ? RenderSettings::Boundary::Exact : RenderSettings::Boundary::Voxel;
  changed();
}

void Session::setMode(bool path) {
  scene.render.mode = path ? RenderSettings::Mode::Path : RenderSettings::Mode::March;
  changed();
}

void Session::setSkyMap(const std::string& path) {
  scene.render.path.skyMap = path.empty() ? "" : checkedSkyMap(path, std::filesystem::current_path().string());
  changed();
}

void Session::setClassification(bool preintegrated) {
  scene.render.classification =
      preintegrated ? RenderSettings::Classification::Preintegrated : RenderSettings::Classification::Point;
  changed();
}

bool Session::waitPasses(int passes) {
  // Refinement stops at the scene's pass count, so the image waited for is exactly `passes`.
  if (scene.render.passes != passes) {
    scene.render.passes = passes;
    changed();
  }
  return frame().scene == sceneNumber_ && frame().passes >= passes;
}

TransferFunction& Session::editedTransferFunction() {
  if (!editing.isDefault() && editing.index() >= scene.groups.size()) editing = GroupId();
  return groupTransferFunction(scene, editing);
}

void Session::open(const std::string& path, const VolumeFileOptions& file) {
  if (opening()) return;
  loadingPath = path;
  loadError.clear();
  jobProgress = std::make_shared<Progress>();
  loadJob_.start(
      [path, file, dirs = dataDirs_, progress = jobProgress] { return loadForViewing(path, dirs, file, *progress); });
}

void Session::poll() {
  pollLoad();
  pollTree();
  pollSegmentation();
}

void Session::pollLoad() {
  if (segmentJob_.running()) return;  // it reads the current volume: let it finish first
  std::optional<Loaded> l;
  try {
    l = loadJob_.take();
  } catch (const std::exception& e) {
    loadError = e.what();
    fail(loadError);
  }
  if (!l) return;
  worker_.reset();  // it renders the old volume
  scene = std::move(l->scene);
  opened_ = scene.render;
  scene.render.width = imageSize[0];
  scene.render.height = imageSize[1];
  data = std::move(l->data);
  editing = GroupId();
  selection.clear();
  segmentation = l->segmented.segmentation;
  auto gone = [count = uint32_t(segmentCount())](uint32_t id) { return id >= count; };  // named by the file
  std::erase_if(scene.hidden, gone);
  for (SegmentGroup& g : scene.groups) std::erase_if(g.segments, gone);
  history_.reset(classification());
  takeSegmentation(std::move(l->segmented), false);
  shownFrame_.reset();
  changedAt_.clear();
  worker_ = std::make_unique<RenderWorker>(data.volume, segmentation, scene, published_);
  // Saves go to the working folder, not beside the volume (a data folder may be shared or read-only).
  const std::string stem = std::filesystem::path(loadingPath).stem().string();
  sessionPath = stem + ".session.json";
  imagePath = stem + ".view.png";
  ++sceneVersion;
  ++topologyVersion;
}

void Session::setThreshold(double fraction) {
  scene.persistence = std::clamp(fraction, 0.0, 1.0);
  scene.relative = true;
  if (segmentJob_.running()) {
    pendingThreshold_ = scene.persistence;
    return;
  }
  segmentJob_.start([this, f = scene.persistence] { return segmentAt(data.volume, data.topology, f); });
}

void Session::setSegmentCount(size_t count) {
  const double range = absoluteThreshold(data.topology, 1);
  setThreshold(range > 0 ? thresholdForSegmentCount(data.topology, count) / range : 0);
}

void Session::pollSegmentation() {
  std::optional<Segmented> s;
  try {
    s = segmentJob_.take();
  } catch (const std::exception& e) {
    fail(e.what());
    message = e.what();
  }
  if (s) takeSegmentation(std::move(*s), true);
  if (!segmentJob_.running() && pendingThreshold_) {
    const double f = *pendingThreshold_;
    pendingThreshold_.reset();
    setThreshold(f);
  }
}

// The classification is carried to the new segments by voxel overlap (what could not be is said in
// `message`); with `rebuild` the render thread rebuilds the segment volume.
void Session::takeSegmentation(Segmented s, bool rebuild) {
  message.clear();
  segmentation = std::move(s.segmentation);
  histograms = std::move(s.histograms);
  restore();
  ++segmentationVersion;
  if (rebuild) noteChange(worker_->rebuild(segmentation, shownScene()), false);
}

void Session::setTree(TreeType type, MeshConvention mesh) {
  if ((type == scene.tree && mesh == scene.mesh) || busy()) return;
  scene.tree = type;
  scene.mesh = mesh;
  jobProgress = std::make_shared<Progress>();
  treeJob_.start([this, type, mesh, f = scene.persistence, progress = jobProgress] {
    Topology t = computeTopology(data.volume, type, mesh, *progress);
    Segmented s = segmentAt(data.volume, t, f);
    return std::pair{std::move(t), std::move(s)};
  });
}

void Session::pollTree() {
  if (segmentJob_.running()) return;
  std::optional<std::pair<Topology, Segmented>> t;
  try {
    t = treeJob_.take();
  } catch (const std::exception& e) {
    scene.tree = data.topology.type;
    scene.mesh = data.topology.mesh;
    message = e.what();
    fail(message);
  }
  if (!t) return;
  data.topology = std::move(t->first);
  ++topologyVersion;
  takeSegmentation(std::move(t->second), true);
}

bool Session::takeFrame(std::optional<Change>* firstImageOf) {
  if (!worker_) return false;
  std::shared_ptr<const Frame> latest = worker_->latest(frame().version);
  if (!latest) return false;
  shownFrame_ = std::move(latest);
  if (auto c = changedAt_.find(shownFrame_->scene); c != changedAt_.end()) {
    if (firstImageOf) *firstImageOf = c->second;
    changedAt_.erase(changedAt_.begin(), std::next(c));  // older changes were superseded
  }
  return true;
}

const Frame& Session::frame() const {
  static const Frame none;
  return shownFrame_ ? *shownFrame_ : none;
}

const std::vector<float>& Session::histogram() {
  std::vector<uint32_t> ids = selection;
  if (ids.empty()) ids = segmentsOfGroup(scene, editing, segmentCount());
  if (ids == histogramSegments_) return histogram_;
  histogramSegments_ = ids;
  histogram_ = logHistogram(histograms, ids);
  return histogram_;
}

void Session::close() {
  jobProgress->cancel();
  worker_.reset();
}

}  // namespace topovol
