// The files `topovol analyze` writes: pairs as CSV, the simplified tree as JSON, segment ids as raw,
// each to a stream (the command writes them all or none, see OutputBatch).
#pragma once

#include <iosfwd>
#include <string>

#include "topology/topology.h"

namespace topovol {

// birth_vertex,death_vertex,birth_value,death_value,pair_type; one row per pair.
void writePairsCsv(const Topology& topology, std::ostream& out);

// The persistence curve: threshold,pairs, where `pairs` have persistence >= threshold.
void writeCurveCsv(const Topology& topology, std::ostream& out);

// The unsimplified tree in TTK's layout: nodes (node_id,vertex_id,x,y,z,value,type,n_down_arcs,
// n_up_arcs) and arcs (arc_id,lower_vertex,upper_vertex,lower_value,upper_value,n_regular_vertices).
void writeNodesCsv(const Topology& t, const Volume& volume, std::ostream& out);
void writeArcsCsv(const Tree& tree, const Volume& volume, std::ostream& out);

// The simplified tree: nodes (vertex, value, type) and arcs (segment id, end nodes, voxel count,
// value range, bounding box, histogram of `bins` bins over the volume's value range).
void writeTreeJson(const Topology& topology, const Segmentation& segmentation, const Volume& volume, int bins,
                   std::ostream& out);

// One uint32 segment id per voxel, in the volume's layout.
void writeSegmentsRaw(const Segmentation& segmentation, std::ostream& out);

// Shortest text that reads back as the same double.
std::string formatNumber(double value);

}  // namespace topovol
