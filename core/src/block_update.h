// The dense integration's last step: its marks applied to the tree a block at a time.
#pragma once

#include <octomap/OcTree.h>

#include "cell_update.h"
#include "simd/ray_walker.h"

namespace vantage::internal {

// Gives each voxel of the key box [lo, hi] that `map` marks (1: a ray passed it, 2: a ray ended
// in it; occupied wins) its one update by `update`, and leaves the tree as updateNode's descents
// would leave it: every node on the way pruned where its children allow, else holding their
// maximum (leaf for leaf and node for node, for a tree that was pruned before). The descent goes
// a block at a time: a block of voxels that are all marked alike and that the tree holds in one
// node (a pruned one, a voxel, or none) is one update of that node, where updateNode made a node
// per voxel and prune() took them back. The marks of a voxel it updates through updateNode (the
// first, when the tree is empty) are cleared.
void ApplyMarksByBlock(octomap::OcTree* tree, const CellUpdate& update, const KeyMap& map,
                       const int lo[3], const int hi[3]);

}  // namespace vantage::internal
