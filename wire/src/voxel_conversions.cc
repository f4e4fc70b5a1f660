// Voxels on the wire: the GetVoxels query, classes and batches.
#include <bit>
#include <cmath>
#include <cstring>

#include "vantage/wire/conversions.h"

namespace vantage::wire {

Status FromProto(const v1::GetVoxelsRequest& proto, VoxelQuery* query) {
  *query = VoxelQuery{};
  for (const int value : proto.classes()) {
    switch (value) {
      case v1::VOXEL_CLASS_FREE:
        query->classes.push_back(VoxelFilter::kFree);
        break;
      case v1::VOXEL_CLASS_UNKNOWN:
        query->classes.push_back(VoxelFilter::kUnknown);
        break;
      case v1::VOXEL_CLASS_OCCUPIED:
        query->classes.push_back(VoxelFilter::kOccupied);
        break;
      case v1::VOXEL_CLASS_VISIBLE_UNKNOWN:
        query->classes.push_back(VoxelFilter::kVisibleUnknown);
        break;
      case v1::VOXEL_CLASS_FRONTIER_UNKNOWN:
        query->classes.push_back(VoxelFilter::kFrontierUnknown);
        break;
      default:
        return Status::InvalidArgument("classes: " + std::to_string(value) +
                                       " is not a voxel class");
    }
  }
  if (proto.has_box()) {
    Box box;
    VANTAGE_RETURN_IF_ERROR(FromProto(proto.box(), "box", &box));
    query->box = box;
  }
  return ValidateVoxelQuery(*query);
}

v1::VoxelClass ToProto(VoxelClass voxel_class) {
  switch (voxel_class) {
    case VoxelClass::kFree:
      return v1::VOXEL_CLASS_FREE;
    case VoxelClass::kUnknown:
      return v1::VOXEL_CLASS_UNKNOWN;
    case VoxelClass::kOccupied:
      return v1::VOXEL_CLASS_OCCUPIED;
  }
  return v1::VOXEL_CLASS_UNSPECIFIED;
}

StatusOr<VoxelClass> FromProto(v1::VoxelClass voxel_class) {
  switch (voxel_class) {
    case v1::VOXEL_CLASS_FREE:
      return VoxelClass::kFree;
    case v1::VOXEL_CLASS_UNKNOWN:
      return VoxelClass::kUnknown;
    case v1::VOXEL_CLASS_OCCUPIED:
      return VoxelClass::kOccupied;
    default:
      return Status::InvalidArgument("voxel class " + std::to_string(int(voxel_class)) +
                                     " is not a class a voxel has");
  }
}

void ToProto(const std::vector<VoxelRecord>& voxels, double resolution, v1::VoxelBatch* proto) {
  proto->set_resolution(resolution);
  std::vector<Vec3> centres;
  centres.reserve(voxels.size());
  for (const VoxelRecord& voxel : voxels) {
    centres.push_back(voxel.centre);
    proto->add_probabilities(voxel.probability);
    proto->add_classes(ToProto(voxel.voxel_class));
  }
  proto->mutable_centers()->append(PointsToBytes(centres));
}

}  // namespace vantage::wire
