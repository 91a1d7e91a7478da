// The window's session without the window: the open scene and what was computed from it, the
// background jobs (open, another tree, another threshold), the edits the panels and the script
// make, and the render thread. Nothing here draws, so tests drive it as the window does.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ui/background_job.h"
#include "ui/classification.h"
#include "ui/edit_history.h"
#include "ui/render_worker.h"
#include "ui/viewer_loading.h"

namespace topovol {

struct Session {
  using Clock = std::chrono::steady_clock;
  struct Change {  // a scene handed to the render thread
    Clock::time_point at;
    bool cameraMove = false;
  };

  // `published` is called on the render thread after each new frame (the window wakes on it).
  explicit Session(std::vector<std::string> dataDirs, std::function<void()> published = {});
  ~Session() { close(); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  Scene scene;
  SceneData data;  // its segmentation is moved into `segmentation`
  std::shared_ptr<const Segmentation> segmentation;
  std::vector<int64_t> histograms;          // kHistogramBins per segment
  std::vector<uint32_t> selection;          // segments picked in the tree widget; empty: no filter
  GroupId editing;                          // whose transfer function the editor edits
  std::array<int, 2> imageSize{1280, 720};  // of the window's framebuffer
  std::string sessionPath, imagePath;       // where the buttons save
  std::string message, loadError;           // what the last save or job said; why the last open failed
  bool gesture = false;                     // a drag is going on: its edits are one undo step
  std::string loadingPath;                  // of the last open()
  bool failed = false;                      // something failed (the script's exit status)
  // Count the scenes opened, the trees and the segmentations taken (panels redo their layouts).
  uint64_t sceneVersion = 0, topologyVersion = 0, segmentationVersion = 0;
  std::shared_ptr<Progress> jobProgress = std::make_shared<Progress>();  // of the open or tree job

  bool loaded() const { return worker_ != nullptr; }
  bool busy() const { return loadJob_.running() || treeJob_.running() || segmentJob_.running(); }
  bool opening() const { return loadJob_.running() || treeJob_.running(); }            // the open button waits
  double treeSeconds() const { return treeJob_.running() ? treeJob_.seconds() : -1; }  // -1: no tree computing
  bool simplifying() const { return segmentJob_.running(); }
  std::optional<Progress::Snapshot> renderBuild() const {  // nothing when not building
    return worker_ ? worker_->building() : std::nullopt;
  }
  size_t segmentCount() const { return segmentation ? segmentation->segments.size() : 0; }

  // What is shown: the scene, and with a selection only the selected segments.
  Scene shownScene() const;
  // Saves the shown scene with the image size and passes it was opened with (the window's size and
  // a script's wait-passes are not the scene's); the volume's path relative where it can be.
  void saveSceneTo(const std::string& path) const;

  // Opens a scene file or a volume file in the background; the current session stays until the
  // new one is ready, and stays if it fails.
  void open(const std::string& path, const VolumeFileOptions& file = {});
  // Takes what the background jobs finished; call once a frame.
  void poll();

  // Edits: each hands the changed scene to the render thread, and each change of the
  // classification or a transfer function is one undo step.
  void changed();  // after an edit made on `scene` directly
  void moved();    // after a camera move
  void setHidden(uint32_t id, bool hidden);
  // add: ctrl-click, adds to or takes from the selection. The editor turns to the picked segment's group.
  void select(uint32_t id, bool add);
  void clearSelection();
  // A click on the image at (px, py), in the render's pixels: selects the segment whose sample is
  // the first visible along that pixel's ray (add: as select()), or, with nothing visible there and
  // no add, clears the selection. False (nothing changes) until the renderer shows the segmentation.
  bool pickAt(double px, double py, bool add);
  void setBoundary(bool exact);  // the render thread rebuilds the first time exact ones are asked for
  void setClassification(bool preintegrated);
  void setMode(bool path);  // render.mode: the path tracer or the marcher
  // The path tracer's sky: the EXR map at `path` (relative to the working folder), or "" for the
  // gradient. Throws InputError for a path checkedSkyMap refuses (the map is read by the renderer).
  void setSkyMap(const std::string& path);
  // A new threshold (a fraction of the value range): re-simplified in the background from the
  // hierarchy computed once; asked for again while it runs, the latest wins.
  void setThreshold(double fraction);
  // The threshold leaving about `count` segments (thresholdForSegmentCount), as setThreshold.
  void setSegmentCount(size_t count);
  // Another tree: computed in the background while the current one stays shown.
  void setTree(TreeType type, MeshConvention mesh);
  // Whether the image shown is of the latest change (what a click on it picks from).
  bool imageCurrent() const { return worker_ && shownFrame_ && shownFrame_->scene == sceneNumber_; }
  // Refines to exactly `passes` passes; true once the image shown has them.
  bool waitPasses(int passes);
  TransferFunction& editedTransferFunction();
  // Undoes (redoes) the last classification or transfer-function edit; false if there is none.
  bool undo();
  bool redo();
  const EditHistory& history() const { return history_; }
  // The groups, hidden segments, selection and transfer functions as they are now.
  Classification classification() const;

  // The latest frame from the render thread, if newer than the one shown; with it, the change
  // whose first image it is, if it is one.
  bool takeFrame(std::optional<Change>* firstImageOf = nullptr);
  const Frame& frame() const;

  // The value histogram (log-scaled to [0, 1], kHistogramBins) of the selected segments, or
  // without a selection of those the edited transfer function colours, and how many it counts.
  const std::vector<float>& histogram();
  size_t histogramSegmentCount() const { return histogramSegments_.size(); }

  // Stops a tree still being computed (at its next check) and the render thread.
  void close();

 private:
  void fail(const std::string& what);
  void noteChange(uint64_t number, bool cameraMove);
  void takeSegmentation(Segmented s, bool rebuild);
  void apply(const Classification& c);  // into scene, selection and editing
  void restore();                       // the history's current state, carried to today's segments
  void pollLoad(), pollTree(), pollSegmentation();

  std::vector<std::string> dataDirs_;
  RenderSettings opened_;  // the scene's render settings as it was opened
  std::function<void()> published_;
  std::unique_ptr<RenderWorker> worker_;     // exists once a scene is loaded
  std::shared_ptr<const Frame> shownFrame_;  // the latest from the worker
  uint64_t sceneNumber_ = 0;                 // of the last change handed to the worker
  std::map<uint64_t, Change> changedAt_;
  BackgroundJob<Loaded> loadJob_;
  BackgroundJob<std::pair<Topology, Segmented>> treeJob_;
  BackgroundJob<Segmented> segmentJob_;
  std::optional<double> pendingThreshold_;               // asked for while segmentJob_ ran
  std::vector<uint32_t> histogramSegments_{UINT32_MAX};  // whose values histogram_ counts
  std::vector<float> histogram_;
  EditHistory history_;
  Classification carried_;  // history_.current() on today's segmentation: what edits are told from
  bool lastWasGesture_ = false;
};

}  // namespace topovol
