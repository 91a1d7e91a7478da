// The contour tree from the augmented join and split trees (Carr, Snoeyink and Axen 2003).
#pragma once

#include <cstdint>
#include <vector>

#include "topology/merge_tree.h"

namespace topovol {

// Merges the two augmented trees by repeatedly removing a leaf of the contour tree: a vertex with
// no join-tree child and one split-tree child is a lower leaf, its contour-tree arc goes to its
// join-tree parent; an upper leaf likewise. Consumes both trees (their arrays are reused).
// Returns one contour-tree edge per vertex (to neighbor[v]; -1 for the last vertex), for buildTree.
// Cost: O(n), serial.
LargeVector<int32_t> mergeContourTree(AugmentedMergeTree&& join, AugmentedMergeTree&& split);

}  // namespace topovol
