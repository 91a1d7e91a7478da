// The renderer: building grids, bricks and tables for a scene; tiles and passes over TBB.
#include "render/renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <utility>

#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "render/brick_bounds.h"
#include "render/brick_bvh.h"
#include "render/grids/segment_volume.h"
#include "render/path_tracer.h"
#include "render/pixel_ray.h"
#include "render/ray_marcher.h"
#include "render/scene/scene.h"
#include "render/segment_rule.h"
#include "render/visible_cells.h"
#include "topology/base/base.h"

namespace topovol {

namespace {

constexpr int kTile = 16;

// Per leaf, the table every sample in it takes by the nearest-voxel rule (its voxels'), or
// kMixedLeaf. (The exact rule's: uniformCornerCells.)
std::vector<uint32_t> tablesOfLeaves(const BrickPool& pool, const std::vector<uint32_t>& tableOfSegment) {
  std::vector<uint32_t> out(pool.leaves.size());
  tbb::parallel_for(size_t{0}, out.size(), [&](size_t c) {
    const uint32_t* labels = pool.labels.data() + c * kLeafVoxels;
    const uint32_t first = tableOf(tableOfSegment, labels[0]);
    out[c] = std::all_of(labels, labels + kLeafVoxels, [&](uint32_t l) { return tableOf(tableOfSegment, l) == first; })
                 ? first
                 : kMixedLeaf;
  });
  return out;
}

using Pixels = std::array<std::array<int, 2>, kPacketSize>;  // x, y

void addCounts(const MarchScratch& s, PassStats& stats) { stats.samples += s.samples, stats.leaves += s.leaves; }
void addCounts(const PathScratch& s, PassStats& stats) { stats.samples += s.collisions, stats.capped += s.capped; }

// Calls shade(pixels, n, scratch) for every block of n <= kPacketSize pixels (4 wide, 2 high: rays
// that stay close together, as Embree's packets like) of a width x height image, in parallel over
// tiles, each with its Scratch (MarchScratch or PathScratch).
template <class Scratch, class F>
PassStats forEachPacket(int width, int height, const std::atomic<bool>* cancel, F&& shade) {
  PassStats stats;
  std::mutex counting;
  tbb::parallel_for(
      tbb::blocked_range2d<int>(0, height, kTile, 0, width, kTile),
      [&](const tbb::blocked_range2d<int>& r) {
        if (cancel && cancel->load(std::memory_order_relaxed)) return;
        Scratch scratch;
        for (int y0 = r.rows().begin(); y0 < r.rows().end(); y0 += 2)
          for (int x0 = r.cols().begin(); x0 < r.cols().end(); x0 += kPacketSize / 2) {
            Pixels pixels;
            int n = 0;
            for (int y = y0; y < std::min(y0 + 2, r.rows().end()); ++y)
              for (int x = x0; x < std::min(x0 + kPacketSize / 2, r.cols().end()); ++x) pixels[n++] = {x, y};
            shade(pixels, n, scratch);
          }
        const std::lock_guard<std::mutex> lock(counting);
        addCounts(scratch, stats);
      },
      tbb::simple_partitioner());
  stats.rays = int64_t(width) * height;
  stats.cancelled = cancel && cancel->load();
  return stats;
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// One table per distinct transfer function: groups that share one share a table, so that no
// boundary is drawn (or split) between them.
struct SceneTables {
  std::vector<const TransferFunction*> functions;  // by table
  std::vector<uint32_t> tableOfSegment;            // kNoTable for hidden segments
  std::vector<uint32_t> tableOfSegmentShown;       // as if none were hidden
  std::vector<uint32_t> tableOfBrick;              // hidden ones too: Embree switches those off
};

SceneTables sceneTables(const Scene& scene, size_t segmentCount, const BrickPool& pool) {
  SceneTables t;
  const std::vector<GroupId> groups = segmentGroups(scene, segmentCount);
  std::vector<uint32_t> tableOfGroup;  // by GroupId::code()
  for (size_t code = 0; code <= scene.groups.size(); ++code) {
    const TransferFunction& tf = groupTransferFunction(scene, code == 0 ? GroupId() : GroupId::group(code - 1));
    auto same =
        std::find_if(t.functions.begin(), t.functions.end(), [&](const TransferFunction* f) { return *f == tf; });
    tableOfGroup.push_back(uint32_t(same - t.functions.begin()));
    if (same == t.functions.end()) t.functions.push_back(&tf);
  }
  t.tableOfSegment.resize(groups.size());
  for (size_t id = 0; id < groups.size(); ++id) t.tableOfSegment[id] = tableOfGroup[groups[id].code()];
  t.tableOfSegmentShown = t.tableOfSegment;
  for (uint32_t id : scene.hidden) t.tableOfSegment[id] = kNoTable;
  t.tableOfBrick.resize(pool.bricks.size());
  for (size_t b = 0; b < t.tableOfBrick.size(); ++b)
    t.tableOfBrick[b] = tableOfGroup[groups[pool.bricks[b].segment].code()];
  return t;
}

MarchSettings marchSettings(const RenderSettings& r, double minSpacing) {
  MarchSettings m;
  m.step = r.step * minSpacing;
  m.stepVoxels = float(r.step);
  m.termination = float(r.termination);
  m.shading = r.shading;
  m.skipping = r.skipping;
  m.preintegrated = r.classification == RenderSettings::Classification::Preintegrated;
  const auto& l = r.light.direction;
  const double n = length(l);
  m.towardsLight = {-l[0] / n, -l[1] / n, -l[2] / n};
  m.ambient = float(r.light.ambient);
  m.diffuse = float(r.light.diffuse);
  m.specular = float(r.light.specular);
  m.shininess = SpecularPower(float(r.light.shininess));
  for (int c = 0; c < 3; ++c) m.background[c] = srgbToLinear(float(r.background[c]));
  return m;
}

}  // namespace

struct Renderer::State {
  std::string sceneFile;
  int previewFactor = 4;
  size_t segmentCount = 0;
  std::vector<char> built;  // segments with bricks
  double lo = 0, hi = 0;    // value range, as stored (float)
  double minSpacing = 1;
  Camera framed;  // used when a scene has no camera
  BrickPool pool;
  std::vector<uint32_t> tableOfBrick;  // per brick, the table the Embree scene was built for
  std::unique_ptr<BrickBvh> bvh;
  RenderMemory memory;

  std::vector<TransferTable> tables;
  std::vector<TransferTable> previewTables;  // for the preview's step, when it differs
  MarchScene previewMarch;                   // the preview: a step of at least a voxel
  std::vector<uint32_t> tableOfSegment;
  std::vector<uint32_t> tableOfLeaf;
  bool exact = false;                    // tableOfLeaf, uniformCorners and bvh were made for exact boundaries
  SegmentHierarchy hierarchy;            // with pool.cornerLabels, when a scene asked for exact boundaries
  std::vector<uint64_t> uniformCorners;  // uniformCornerCells for tableOfSegment (exact boundaries)
  std::vector<uint64_t> visibleCells;    // VisibleSpace::voxelCellBits for tableOfLeaf and the functions below
  std::vector<TransferFunction> visibleFor;
  MarchScene march;
  bool pathMode = false;  // passes trace paths (render.mode "path") through `path`
  std::vector<TransferTable> pathTables;
  // What path.medium was made for (a camera or light move keeps it): functions, density, segments' tables.
  std::vector<TransferFunction> mediumFunctions;
  double mediumPerWorldUnit = 0;
  std::vector<uint32_t> mediumTableOfSegment;
  bool mediumExact = false;
  PathScene path;
  std::optional<EnvironmentMap> skyMap;  // render.path.sky.map, read once per path
  std::string skyMapPath;
  Camera camera;
  int width = 0, height = 0;
  Image sum, pass, preview;
  int passes = 0;

  int integratedReach = -1;  // the stepReach the Embree scene was built for; -1: point samples
  bool widenedBits = false;  // visibleCells are widened for pre-integrated steps

  // Tables, leaf tables, visible space and the Embree scene for `t`, each rebuilt only if it changed.
  void useTables(SceneTables& t, bool exactRule, bool preintegrated, float stepVoxels);
  void setPreview(const std::vector<const TransferFunction*>& functions, double step);
  // The path scene for `r`, its medium remade only if what it depends on changed.
  void usePath(const std::vector<const TransferFunction*>& functions, const RenderSettings& r);
  void setImageSize(int width, int height);
};

Renderer::Renderer(const Volume& volume, const Segmentation& segmentation, const Scene& scene, RendererOptions options)
    : state_(std::make_unique<State>()) {
  State& st = *state_;
  st.sceneFile = scene.file;
  st.previewFactor = std::max(1, options.previewFactor);
  st.segmentCount = segmentation.segments.size();
  segmentGroups(scene, st.segmentCount);  // fail on bad ids before the heavy work
  st.built = options.allSegments ? std::vector<char>(st.segmentCount, 1) : shownSegments(scene, st.segmentCount);
  // Stage k of kBuildStages: k - 1 done.
  auto stage = [&](int k, const char* name) {
    if (!options.progress) return;
    options.progress->begin(name, kBuildStages, "stages");
    options.progress->advance(k - 1);
  };
  stage(1, "segment grids");
  // Two voxels of border for gradients and for pre-integration's widened voxel-cell bits.
  const bool preintegrated = scene.render.classification == RenderSettings::Classification::Preintegrated;
  const int border = (scene.render.shading || options.gradients || preintegrated) ? 2 : 1;
  const bool exact = scene.render.boundary == RenderSettings::Boundary::Exact;
  if (exact) st.hierarchy = segmentHierarchy(segmentation);
  {
    // Exact, a built segment can reach leaves between other segments' voxels, far from its own.
    const bool allBuilt = std::all_of(st.built.begin(), st.built.end(), [](char b) { return b; });
    const SegmentVolume segmentVolume(
        volume, segmentation, st.built, border, exact,
        exact && !allBuilt ? leavesReaching(volume.dims, segmentation.voxelSegment, st.hierarchy, st.built)
                           : std::vector<char>{});
    const GridInfo values = segmentVolume.valueGrid(), segments = segmentVolume.segmentGrid();
    st.memory.grids = values.bytes + segments.bytes;
    st.memory.gridLeaves = values.leaves + segments.leaves;
    st.memory.activeVoxels = segments.activeVoxels;
    stage(2, "bricks");
    st.pool = segmentVolume.bricks(volume);  // the grids go; the marcher reads only the bricks
  }
  stage(3, "corner labels");
  if (exact) {
    addCornerLabels(st.pool, segmentation.voxelSegment);
    addReachBricks(st.pool, st.hierarchy, st.built);
  }
  st.memory.bricks = st.pool.bytes();
  st.memory.brickCount = int64_t(st.pool.bricks.size());
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  const auto range = valueRange(volume);
  st.lo = std::clamp(range[0], -kFloatMax, kFloatMax);
  st.hi = std::clamp(range[1], -kFloatMax, kFloatMax);
  st.minSpacing = *std::min_element(volume.spacing.begin(), volume.spacing.end());
  st.framed = frameVolume(volume);
  st.march.pool = &st.pool;
  st.march.tables = &st.tables;
  st.march.tableOfSegment = &st.tableOfSegment;
  st.march.tableOfLeaf = &st.tableOfLeaf;
  st.march.origin = volume.origin;
  st.march.spacing = volume.spacing;
  stage(4, "Embree bricks");
  setScene(scene);
}

Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;
Renderer::~Renderer() = default;

bool Renderer::canApply(const Scene& scene) const {
  const State& st = *state_;
  if ((scene.render.shading || scene.render.classification == RenderSettings::Classification::Preintegrated) &&
      st.pool.border < 2)
    return false;
  if (scene.render.boundary == RenderSettings::Boundary::Exact && st.pool.cornerLabels.empty() &&
      !st.pool.leaves.empty())
    return false;
  const std::vector<char> shown = shownSegments(scene, st.segmentCount);
  for (size_t s = 0; s < st.segmentCount; ++s)
    if (shown[s] && !st.built[s]) return false;
  return true;
}

void Renderer::setScene(const Scene& scene) {
  if (!canApply(scene)) throw std::logic_error("Renderer::setScene: the scene needs a rebuild");
  State& st = *state_;
  const RenderSettings& r = scene.render;
  SceneTables tables = sceneTables(scene, st.segmentCount, st.pool);
  for (size_t s = 0; s < st.segmentCount; ++s)
    if (!st.built[s]) tables.tableOfSegmentShown[s] = kNoTable;  // (never shown without a rebuild)
  st.useTables(tables, r.boundary == RenderSettings::Boundary::Exact && !st.pool.cornerLabels.empty(),
               r.classification == RenderSettings::Classification::Preintegrated, float(r.step));
  st.bvh->setVisible(shownSegments(scene, st.segmentCount));
  st.march.settings = marchSettings(r, st.minSpacing);
  st.pathMode = r.mode == RenderSettings::Mode::Path;
  if (st.pathMode) st.usePath(tables.functions, r);
  st.setPreview(tables.functions, r.step);
  st.camera = scene.camera ? *scene.camera : st.framed;
  st.setImageSize(r.width, r.height);
}

void Renderer::State::useTables(SceneTables& t, bool exactRule, bool preintegrated, float stepVoxels) {
  const bool ruleChanged = exactRule != exact;
  exact = exactRule;
  const bool newLeafTables = t.tableOfSegment != tableOfSegment || tableOfLeaf.empty() || ruleChanged;
  if (newLeafTables) {  // not on a camera move
    tableOfSegment = std::move(t.tableOfSegment);
    if (exact) {
      UniformCells uniform = uniformCornerCells(pool, hierarchy, tableOfSegment);
      tableOfLeaf = std::move(uniform.tableOfLeaf);
      uniformCorners = std::move(uniform.bits);
    } else {
      tableOfLeaf = tablesOfLeaves(pool, tableOfSegment);
      uniformCorners.clear();
    }
  }
  march.hierarchy = exact ? &hierarchy : nullptr;
  march.uniformCorners = &uniformCorners;
  tables.clear();
  for (const TransferFunction* tf : t.functions) tables.emplace_back(*tf, lo, hi, stepVoxels, preintegrated);
  const bool sameFunctions = std::equal(t.functions.begin(), t.functions.end(), visibleFor.begin(), visibleFor.end(),
                                        [](const TransferFunction* f, const TransferFunction& g) { return *f == g; });
  // Only with new transfer functions do the bricks' boxes change, and only then is the Embree scene
  // rebuilt (hidden segments are switched off in it); the voxel cells' bits change with hiding too.
  // A pre-integrated step of at most a voxel ends in a cell whose 3^3 neighbours hold both its
  // samples; a longer one is marched everywhere in the bricks.
  const bool widened = preintegrated && stepVoxels <= 1;
  const bool newVoxelCellBits = newLeafTables || !sameFunctions || widened != widenedBits;  // not on a camera move
  const int reach = preintegrated ? stepReach(stepVoxels) : -1;
  const bool newBricks =
      !bvh || t.tableOfBrick != tableOfBrick || !sameFunctions || ruleChanged || reach != integratedReach;
  VisibleSpace visible;
  const bool voxelBoxes = newBricks && !exact && !preintegrated;
  if (newVoxelCellBits || voxelBoxes)
    visible = visibleSpace(pool, newVoxelCellBits ? tableOfLeaf : std::vector<uint32_t>{},
                           voxelBoxes ? t.tableOfBrick : std::vector<uint32_t>{}, tables, widened);
  if (newVoxelCellBits) {
    visibleCells = std::move(visible.voxelCellBits);
    if (exact && !preintegrated)
      clearMixedLeafCells(pool, tableOfLeaf, uniformCorners, tableOfSegment, tables, visibleCells);
    widenedBits = widened;
    visibleFor.clear();
    for (const TransferFunction* tf : t.functions) visibleFor.push_back(*tf);
  }
  march.visibleCells = preintegrated && !widened ? nullptr : &visibleCells;
  if (newBricks) {
    bvh.reset();
    const std::vector<std::array<float, 2>> ranges =
        preintegrated ? stepRanges(pool, stepVoxels) : std::vector<std::array<float, 2>>{};
    // Exact with point samples: bounds clipped to the cells visible with every segment shown, so
    // that showing one needs no rebuild.
    UniformCells shown;
    std::vector<uint64_t> shownBits;
    if (exact && !preintegrated && t.tableOfSegmentShown != tableOfSegment) {
      shown = uniformCornerCells(pool, hierarchy, t.tableOfSegmentShown);
      shownBits = visibleSpace(pool, shown.tableOfLeaf, {}, tables).voxelCellBits;
    } else if (exact && !preintegrated) {
      shown.tableOfLeaf = tableOfLeaf, shownBits = visibleCells;
    }
    bvh = std::make_unique<BrickBvh>(
        pool, exact           ? exactBounds(pool, t.tableOfBrick, tables, ranges, shown.tableOfLeaf, shownBits)
              : preintegrated ? integratedBounds(pool, t.tableOfBrick, tables, ranges)
                              : nearestVoxelBounds(pool, std::move(visible.brickBoxes)));
    tableOfBrick = std::move(t.tableOfBrick);
    integratedReach = reach;
    march.bvh = bvh.get();
  }
}

namespace {

EnvironmentMap readSkyMap(const std::string& sceneFile, const std::string& path) {
  try {
    return EnvironmentMap::read(path);
  } catch (const InputError& e) {
    throw InputError(sceneFile + ": render.path.sky.map: " + e.what());
  }
}

}  // namespace

void checkSkyMap(const Scene& scene) {
  if (scene.render.mode == RenderSettings::Mode::Path && !scene.render.path.skyMap.empty())
    readSkyMap(scene.file, scene.render.path.skyMap);
}

void Renderer::State::usePath(const std::vector<const TransferFunction*>& functions, const RenderSettings& r) {
  const double perWorldUnit = r.path.densityScale / minSpacing;
  const bool sameFunctions =
      std::equal(functions.begin(), functions.end(), mediumFunctions.begin(), mediumFunctions.end(),
                 [](const TransferFunction* f, const TransferFunction& g) { return *f == g; });
  if (!sameFunctions || perWorldUnit != mediumPerWorldUnit || tableOfSegment != mediumTableOfSegment ||
      exact != mediumExact || pathTables.empty()) {
    path.medium = pathMedium(march, functions, lo, hi, perWorldUnit, pathTables);
    mediumFunctions.clear();
    for (const TransferFunction* tf : functions) mediumFunctions.push_back(*tf);
    mediumPerWorldUnit = perWorldUnit;
    mediumTableOfSegment = tableOfSegment;
    mediumExact = exact;
  }
  if (r.path.skyMap.empty()) {
    skyMap.reset(), skyMapPath.clear();
  } else if (r.path.skyMap != skyMapPath) {
    skyMap = readSkyMap(sceneFile, r.path.skyMap);
    skyMapPath = r.path.skyMap;
  }
  path = pathScene(march, path.medium, r, skyMap ? &*skyMap : nullptr);
}

// The preview marches at least a voxel a step (half the work of the scenes' finer steps; the
// opacity correction keeps its look) and takes each sample's segment from its nearest voxel: at
// one ray per previewFactor^2 pixels exact boundaries would show nothing more.
void Renderer::State::setPreview(const std::vector<const TransferFunction*>& functions, double step) {
  previewMarch = march;
  previewMarch.hierarchy = nullptr;
  previewMarch.settings.preintegrated = false;  // point samples lie in the bricks of either classification
  if (step >= 1) return;
  previewTables.clear();
  for (const TransferFunction* tf : functions) previewTables.emplace_back(*tf, lo, hi, 1.0f);
  previewMarch.tables = &previewTables;
  previewMarch.settings.step = minSpacing;
  previewMarch.settings.stepVoxels = 1;
}

void Renderer::State::setImageSize(int w, int h) {
  width = w;
  height = h;
  if (sum.width != w || sum.height != h) {  // a camera move reuses the buffers
    // The frame's buffers and what writing the image adds: about 40 bytes a pixel (measured).
    checkMemory(40.0 * w * h, sceneFile, "a " + std::to_string(w) + "x" + std::to_string(h) + " image");
    sum = Image(w, h);
    pass = Image(w, h);
    preview = Image((w + previewFactor - 1) / previewFactor, (h + previewFactor - 1) / previewFactor);
  } else {
    for (auto* channels : {&sum.rgb, &sum.alpha})  // `pass` and `preview` are written whole
      std::fill(channels->begin(), channels->end(), 0.0f);
  }
  passes = 0;
  memory.frame = int64_t(sum.bytes() + pass.bytes() + preview.bytes());
}

PassStats Renderer::renderPreview() {
  State& st = *state_;
  const auto start = std::chrono::steady_clock::now();
  const PinholeCamera camera(st.camera, st.width, st.height);
  PassStats stats = forEachPacket<MarchScratch>(
      st.preview.width, st.preview.height, nullptr, [&](const Pixels& pixels, int n, MarchScratch& scratch) {
        std::array<Vec3, kPacketSize> dirs;
        std::array<double, kPacketSize> offsets;
        std::array<std::array<float, 4>, kPacketSize> colors;
        for (int i = 0; i < n; ++i) {
          const double px = std::min((pixels[i][0] + 0.5) * st.previewFactor, double(st.width));
          const double py = std::min((pixels[i][1] + 0.5) * st.previewFactor, double(st.height));
          dirs[i] = camera.direction(px, py);
          offsets[i] = 0.5;
        }
        marchPacket(st.previewMarch, camera.eye(), dirs.data(), offsets.data(), n, colors.data(), scratch);
        for (int i = 0; i < n; ++i) st.preview.set(pixels[i][0], pixels[i][1], colors[i]);
      });
  stats.seconds = secondsSince(start);
  return stats;
}

PassStats Renderer::renderPass(const std::atomic<bool>* cancel) {
  State& st = *state_;
  const auto start = std::chrono::steady_clock::now();
  const PinholeCamera camera(st.camera, st.width, st.height);
  const int pass = st.passes + 1;
  // Into a pass buffer first, so that a cancelled pass leaves the running mean untouched.
  auto march = [&](const Pixels& pixels, int n, MarchScratch& scratch) {
    std::array<Vec3, kPacketSize> dirs;
    std::array<double, kPacketSize> offsets;
    std::array<std::array<float, 4>, kPacketSize> colors;
    for (int i = 0; i < n; ++i) {
      const PixelRay ray = pixelRay(camera, st.width, pixels[i][0], pixels[i][1], pass);
      dirs[i] = ray.direction;
      offsets[i] = ray.offset;
    }
    marchPacket(st.march, camera.eye(), dirs.data(), offsets.data(), n, colors.data(), scratch);
    for (int i = 0; i < n; ++i) st.pass.set(pixels[i][0], pixels[i][1], colors[i]);
  };
  auto trace = [&](const Pixels& pixels, int n, PathScratch& scratch) {
    for (int i = 0; i < n; ++i) {
      const auto [x, y] = pixels[i];
      const PixelRay ray = pixelRay(camera, st.width, x, y, pass);
      st.pass.set(x, y, tracePath(st.path, camera.eye(), ray.direction, pixelIndex(st.width, x, y), pass, scratch));
    }
  };
  PassStats stats = st.pathMode ? forEachPacket<PathScratch>(st.width, st.height, cancel, trace)
                                : forEachPacket<MarchScratch>(st.width, st.height, cancel, march);
  if (!stats.cancelled) {
    for (auto [sum, add] : {std::pair{&st.sum.rgb, &st.pass.rgb}, std::pair{&st.sum.alpha, &st.pass.alpha}})
      for (size_t i = 0; i < sum->size(); ++i) (*sum)[i] += (*add)[i];
    st.passes = pass;
  }
  stats.seconds = secondsSince(start);
  return stats;
}

std::optional<uint32_t> Renderer::pick(double px, double py) const {
  const State& st = *state_;
  if (!(px >= 0 && px <= st.width && py >= 0 && py <= st.height)) return std::nullopt;
  const PinholeCamera camera(st.camera, st.width, st.height);
  return firstVisibleSegment(st.march, camera.eye(), camera.direction(px, py), 0.5);
}

int Renderer::passes() const { return state_->passes; }

Image Renderer::image() const {
  const State& st = *state_;
  Image out = st.sum;
  if (st.passes > 0)
    for (auto* channels : {&out.rgb, &out.alpha})
      for (float& v : *channels) v /= float(st.passes);
  return out;
}

const Image& Renderer::preview() const { return state_->preview; }

const Camera& Renderer::camera() const { return state_->camera; }

RenderMemory Renderer::memory() const { return state_->memory; }

}  // namespace topovol
