// The face-neighbourhood rules behind the derived voxel classes and normals, written once for
// both the tree (PartialModel) and the flat snapshot (WorkspaceGrid).
#pragma once

#include <optional>

#include "vantage/partial_model.h"

namespace vantage::internal {

// The six face-neighbour offsets: +x, -x, +y, -y, +z, -z.
inline constexpr int kFaceOffsets[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                           {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};

// class_of(face) gives the class of the neighbour across face (an index into kFaceOffsets).
template <typename ClassOf>
bool HasFaceNeighbour(const ClassOf& class_of, VoxelClass wanted) {
  for (int face = 0; face < 6; ++face) {
    if (class_of(face) == wanted) return true;
  }
  return false;
}

template <typename ClassOf>
bool IsVisibleUnknown(VoxelClass self, const ClassOf& class_of) {
  return self == VoxelClass::kUnknown && HasFaceNeighbour(class_of, VoxelClass::kFree);
}

template <typename ClassOf>
bool IsFrontierUnknown(VoxelClass self, const ClassOf& class_of) {
  return IsVisibleUnknown(self, class_of) && HasFaceNeighbour(class_of, VoxelClass::kOccupied);
}

// Sum of the directions to the free face-neighbours, normalised: the surface normal of an
// occupied or visible-unknown voxel, pointing toward free space.
template <typename ClassOf>
std::optional<Vec3> FreeSpaceNormal(VoxelClass self, const ClassOf& class_of) {
  if (self != VoxelClass::kOccupied && !IsVisibleUnknown(self, class_of)) return std::nullopt;
  Vec3 sum = Vec3::Zero();
  for (int face = 0; face < 6; ++face) {
    if (class_of(face) == VoxelClass::kFree) {
      sum += Vec3(kFaceOffsets[face][0], kFaceOffsets[face][1], kFaceOffsets[face][2]);
    }
  }
  if (sum.squaredNorm() == 0.0) return std::nullopt;
  return sum.normalized();
}

}  // namespace vantage::internal
