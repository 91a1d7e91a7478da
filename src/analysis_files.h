// The files `topovol analyze` writes: pairs as CSV, the simplified tree as JSON, segment ids as raw.
#pragma once

#include <string>

#include "topology/topology.h"

namespace topovol {

// birth_vertex,death_vertex,birth_value,death_value,pair_type; one row per pair.
void writePairsCsv(const Topology& topology, const std::string& path);

// The persistence curve: threshold,pairs, where `pairs` have persistence >= threshold.
void writeCurveCsv(const Topology& topology, const std::string& path);

// The unsimplified tree in TTK's layout: nodes (node_id,vertex_id,x,y,z,value,type,n_down_arcs,
// n_up_arcs) and arcs (arc_id,lower_vertex,upper_vertex,lower_value,upper_value,n_regular_vertices).
void writeNodesCsv(const Topology& t, const Volume& volume, const std::string& path);
void writeArcsCsv(const Tree& tree, const std::string& path);

// The simplified tree: nodes (vertex, value, type) and arcs (segment id, end nodes, voxel count,
// value range, bounding box, histogram of `bins` bins over the volume's value range).
void writeTreeJson(const Topology& topology, const Segmentation& segmentation, const Volume& volume, int bins,
                   const std::string& path);

// One uint32 segment id per voxel, in the volume's layout.
void writeSegmentsRaw(const Segmentation& segmentation, const std::string& path);

// Shortest text that reads back as the same double.
std::string formatNumber(double value);

}  // namespace topovol
