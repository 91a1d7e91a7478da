// The kinds of tree, node and persistence pair TopoVol computes.
#pragma once

#include <cstdint>
#include <string_view>

namespace topovol {

// Join tree: sublevel sets merging, leaves are minima, rooted at the global maximum.
// Split tree: superlevel sets merging, leaves are maxima, rooted at the global minimum.
// Contour tree: both, merged (Carr, Snoeyink and Axen 2003).
enum class TreeType { Join, Split, Contour };

// Which field's topology the trees describe. Freudenthal: the piecewise-linear field on TTK's
// triangulation of the grid (every cube cut into six tetrahedra; results compare with TTK
// vertex for vertex). Trilinear: the trilinear interpolant the renderer samples (6-neighbour
// edges plus the saddles inside faces and cells, which become nodes of their own).
enum class MeshConvention { Freudenthal, Trilinear };

// Node types use TTK's names: saddle1 has two arcs below and one above, saddle2 the reverse;
// degenerate is any other multi-saddle.
enum class NodeType : uint8_t { Minimum, Maximum, Saddle1, Saddle2, Degenerate };

// The type of a node with `down` arcs below and `up` arcs above.
NodeType classifyNode(int down, int up);

enum class PairType { MinSaddle, SaddleMax, Global };

std::string_view treeTypeName(TreeType type);
bool parseTreeType(std::string_view name, TreeType& type);
std::string_view meshConventionName(MeshConvention mesh);
bool parseMeshConvention(std::string_view name, MeshConvention& mesh);
std::string_view nodeTypeName(NodeType type);
std::string_view pairTypeName(PairType type);

struct PersistencePair {
  int32_t birthVertex = -1;
  int32_t deathVertex = -1;
  double birthValue = 0;
  double deathValue = 0;
  PairType type = PairType::MinSaddle;
  double persistence() const { return deathValue - birthValue; }
};

}  // namespace topovol
