// Writers for pairs, tree and segment files.
#include "src/analysis_files.h"

#include <charconv>
#include <map>
#include <ostream>

#include <nlohmann/json.hpp>

namespace topovol {

std::string formatNumber(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

void writePairsCsv(const Topology& t, std::ostream& out) {
  out << "birth_vertex,death_vertex,birth_value,death_value,pair_type\n";
  for (const auto& p : t.pairs)
    out << p.birthVertex << ',' << p.deathVertex << ',' << formatNumber(p.birthValue) << ','
        << formatNumber(p.deathValue) << ',' << pairTypeName(p.type) << '\n';
}

void writeCurveCsv(const Topology& t, std::ostream& out) {
  out << "threshold,pairs\n";
  for (const CurvePoint& p : persistenceCurve(t.pairs)) out << formatNumber(p.threshold) << ',' << p.pairCount << '\n';
}

// A saddle node of the trilinear mesh has a vertex id past the voxels and fractional x, y, z.
void writeNodesCsv(const Topology& t, const Volume& volume, std::ostream& out) {
  out << "node_id,vertex_id,x,y,z,value,type,n_down_arcs,n_up_arcs\n";
  for (std::size_t k = 0; k < t.tree.nodes.size(); ++k) {
    const TreeNode& n = t.tree.nodes[k];
    const auto [x, y, z] = elementPosition(t, volume, n.vertex);
    out << k << ',' << n.vertex << ',' << formatNumber(x) << ',' << formatNumber(y) << ',' << formatNumber(z) << ','
        << formatNumber(n.value) << ',' << nodeTypeName(n.type) << ',' << int(n.downDegree) << ',' << int(n.upDegree)
        << '\n';
  }
}

void writeArcsCsv(const Tree& tree, const Volume& volume, std::ostream& out) {
  out << "arc_id,lower_vertex,upper_vertex,lower_value,upper_value,n_regular_vertices\n";
  const std::vector<int64_t> regular = regularCounts(tree, volume.voxelCount());
  for (std::size_t k = 0; k < tree.arcs.size(); ++k) {
    const TreeNode &lo = tree.nodes[tree.arcs[k].lowerNode], &hi = tree.nodes[tree.arcs[k].upperNode];
    out << k << ',' << lo.vertex << ',' << hi.vertex << ',' << formatNumber(lo.value) << ',' << formatNumber(hi.value)
        << ',' << regular[k] << '\n';
  }
}

void writeTreeJson(const Topology& t, const Segmentation& s, const Volume& volume, int bins, std::ostream& out) {
  using nlohmann::json;
  const auto histograms = segmentHistograms(volume, s, bins, t.valueRange[0], t.valueRange[1]);
  // Nodes of the simplified tree are the ends of its arcs, numbered in vertex order.
  std::map<int32_t, int32_t> nodeId;
  for (const auto& seg : s.segments) {
    nodeId.emplace(seg.lowerNode, 0);
    nodeId.emplace(seg.upperNode, 0);
  }
  std::map<int32_t, NodeType> nodeType;
  for (const auto& seg : s.segments) {
    nodeType[seg.lowerNode] = seg.lowerType;
    nodeType[seg.upperNode] = seg.upperType;
  }
  json nodes = json::array();
  int32_t next = 0;
  for (auto& [treeNode, id] : nodeId) {
    id = next++;
    const TreeNode& n = t.tree.nodes[treeNode];
    nodes.push_back({{"id", id}, {"vertex", n.vertex}, {"value", n.value}, {"type", nodeTypeName(nodeType[treeNode])}});
  }
  json arcs = json::array();
  for (std::size_t k = 0; k < s.segments.size(); ++k) {
    const Segment& seg = s.segments[k];
    const auto first = histograms.begin() + static_cast<std::ptrdiff_t>(k * bins);
    arcs.push_back({{"segment", k},
                    {"lower", nodeId[seg.lowerNode]},
                    {"upper", nodeId[seg.upperNode]},
                    {"voxels", seg.stats.voxelCount},
                    {"value_range", {seg.stats.valueMin, seg.stats.valueMax}},
                    {"bbox", {seg.stats.bboxMin, seg.stats.bboxMax}},
                    {"histogram", std::vector<int64_t>(first, first + bins)}});
  }
  const json doc = {
      {"tree", treeTypeName(t.type)}, {"threshold", s.threshold}, {"dims", volume.dims}, {"value_range", t.valueRange},
      {"histogram_bins", bins},       {"nodes", nodes},           {"arcs", arcs}};
  out << doc.dump(1) << '\n';
}

void writeSegmentsRaw(const Segmentation& s, std::ostream& out) {
  out.write(reinterpret_cast<const char*>(s.voxelSegment.data()),
            static_cast<std::streamsize>(s.voxelSegment.size() * sizeof(int32_t)));
}

}  // namespace topovol
