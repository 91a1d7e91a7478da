// topovol analyze: tree, persistence and simplified segmentation of a volume.
#include <iomanip>
#include <iostream>
#include <map>

#include "render/scene/scene.h"
#include "src/analysis_files.h"
#include "src/commands.h"
#include "topology/base/base.h"

namespace topovol {

namespace {

void printTree(const Tree& tree) {
  std::map<NodeType, int64_t> byType;
  for (const auto& n : tree.nodes) ++byType[n.type];
  std::cout << "tree      " << treeTypeName(tree.type) << ": " << tree.nodes.size() << " nodes (";
  const char* separator = "";
  for (const auto& [type, count] : byType) {
    std::cout << separator << count << " " << nodeTypeName(type);
    separator = ", ";
  }
  std::cout << "), " << tree.arcs.size() << " arcs\n";
}

void printPairs(const std::vector<PersistencePair>& pairs) {
  std::map<PairType, int64_t> byType;
  for (const auto& p : pairs) ++byType[p.type];
  std::cout << "pairs     " << pairs.size();
  const char* separator = " (";
  for (const auto& [type, count] : byType) {
    std::cout << separator << count << " " << pairTypeName(type);
    separator = ", ";
  }
  std::cout << (byType.empty() ? "" : ")") << "\n";
}

}  // namespace

int runAnalyze(const AnalyzeOptions& o, Progress& progress) {
  if (o.persistence < 0 || (o.relative && o.persistence > 1))
    throw InputError("--persistence must be >= 0" + std::string(o.relative ? " and <= 1 with --relative" : ""));
  for (const std::string* out : {&o.pairsCsv, &o.curveCsv, &o.treeJson, &o.segmentsRaw, &o.nodesCsv, &o.arcsCsv})
    if (!out->empty()) checkOutputPath(*out);
  checkOutputsApart({o.pairsCsv, o.curveCsv, o.treeJson, o.segmentsRaw, o.nodesCsv, o.arcsCsv}, {o.volumePath});
  Scene scene;  // the volume file alone, with the command's tree and threshold
  scene.volume.path = o.volumePath;
  scene.volume.file = o.volumeFile;
  scene.tree = o.tree;
  scene.mesh = o.mesh;
  scene.persistence = o.persistence;
  scene.relative = o.relative;
  const SceneData data = prepareScene(scene, progress, Resegment::No);
  const Volume& volume = data.volume;
  const Topology& topology = data.topology;
  const Segmentation& segmentation = data.segmentation;
  const double threshold = data.threshold;
  progress.pause();

  std::cout << "volume    " << o.volumePath << ": " << volume.dims[0] << "x" << volume.dims[1] << "x" << volume.dims[2]
            << " " << scalarTypeName(volume.type) << ", values " << formatNumber(topology.valueRange[0]) << ".."
            << formatNumber(topology.valueRange[1]) << "\n";
  printTree(topology.tree);
  if (o.mesh == MeshConvention::Trilinear)
    std::cout << "mesh      trilinear: " << topology.saddles.size() << " face and body saddles\n";
  printPairs(topology.pairs);
  std::cout << "simplified at persistence " << formatNumber(threshold) << ": " << topology.tree.arcs.size()
            << " arcs -> " << segmentation.segments.size() << " segments\n";
  const double suggested = suggestedThreshold(topology);
  const double range = absoluteThreshold(topology, 1);
  std::cout << std::setprecision(3) << "suggested persistence " << suggested << " ("
            << (range > 0 ? suggested / range : 0) << " of the range): " << segmentCountAt(topology, suggested)
            << " segments\n";
  const StageTimes& t = topology.times;
  std::cout << std::fixed << std::setprecision(3) << "time (s)  load " << data.loadSeconds << ", sort " << t.sort;
  if (o.mesh == MeshConvention::Trilinear) std::cout << ", saddles " << t.saddles;
  std::cout << ", join " << t.join << ", split " << t.split << ", merge " << t.merge << ", arcs " << t.build
            << ", pruning " << t.pruning << ", segmentation " << data.segmentSeconds << "\n";
  std::cout.unsetf(std::ios::floatfield);

  // All outputs or none: each to a temporary file, renamed only when every one is written.
  progress.begin("writing the outputs");
  OutputBatch outputs;
  auto add = [&](const std::string& path, auto write) {
    if (!path.empty()) outputs.add(path, write);
  };
  add(o.pairsCsv, [&](std::ostream& out) { writePairsCsv(topology, out); });
  add(o.curveCsv, [&](std::ostream& out) { writeCurveCsv(topology, out); });
  add(o.treeJson, [&](std::ostream& out) { writeTreeJson(topology, segmentation, volume, o.histogramBins, out); });
  add(o.nodesCsv, [&](std::ostream& out) { writeNodesCsv(topology, volume, out); });
  add(o.arcsCsv, [&](std::ostream& out) { writeArcsCsv(topology.tree, volume, out); });
  add(o.segmentsRaw, [&](std::ostream& out) { writeSegmentsRaw(segmentation, out); });
  outputs.commit();
  return kExitOk;
}

}  // namespace topovol
