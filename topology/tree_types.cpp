// Names of tree, node and pair types, as used in files and on the command line.
#include "topology/tree_types.h"

namespace topovol {

std::string_view treeTypeName(TreeType type) {
  switch (type) {
    case TreeType::Join:
      return "join";
    case TreeType::Split:
      return "split";
    case TreeType::Contour:
      return "contour";
  }
  return "?";
}

bool parseTreeType(std::string_view name, TreeType& type) {
  for (TreeType t : {TreeType::Join, TreeType::Split, TreeType::Contour}) {
    if (treeTypeName(t) == name) {
      type = t;
      return true;
    }
  }
  return false;
}

std::string_view meshConventionName(MeshConvention mesh) {
  return mesh == MeshConvention::Trilinear ? "trilinear" : "freudenthal";
}

bool parseMeshConvention(std::string_view name, MeshConvention& mesh) {
  for (MeshConvention m : {MeshConvention::Freudenthal, MeshConvention::Trilinear}) {
    if (meshConventionName(m) == name) {
      mesh = m;
      return true;
    }
  }
  return false;
}

std::string_view nodeTypeName(NodeType type) {
  switch (type) {
    case NodeType::Minimum:
      return "min";
    case NodeType::Maximum:
      return "max";
    case NodeType::Saddle1:
      return "saddle1";
    case NodeType::Saddle2:
      return "saddle2";
    case NodeType::Degenerate:
      return "degenerate";
  }
  return "?";
}

NodeType classifyNode(int down, int up) {
  if (down == 0) return NodeType::Minimum;
  if (up == 0) return NodeType::Maximum;
  if (down == 2 && up == 1) return NodeType::Saddle1;
  if (down == 1 && up == 2) return NodeType::Saddle2;
  return NodeType::Degenerate;
}

std::string_view pairTypeName(PairType type) {
  switch (type) {
    case PairType::MinSaddle:
      return "min-saddle";
    case PairType::SaddleMax:
      return "saddle-max";
    case PairType::Global:
      return "global";
  }
  return "?";
}

}  // namespace topovol
