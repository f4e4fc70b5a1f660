// Inside LinkBody and LinkCollision: each link shape as FCL geometry, and where it is at a state.
#pragma once

#include <fcl/geometry/collision_geometry.h>

#include <memory>
#include <string>
#include <vector>

#include "vantage/arm_navigation.h"

namespace vantage {

struct LinkBody::Shapes {
  struct Item {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    std::string link;
    LinkShape::Type type = LinkShape::Type::kSphere;
    // A URDF shape: fixed in `frame` at `origin`. A stand-in capsule: from frame to frame + 1.
    bool capsule = false;
    std::size_t frame = 0;
    Pose origin = Pose::Identity();
    Vec3 half = Vec3::Zero();  // a box's half edges; a mesh's bounding box (local, centred)
    Vec3 mesh_centre = Vec3::Zero();
    double radius = 0;
    double half_length = 0;  // a cylinder's or capsule's, along its z
  };
  std::vector<Item> items;

  // The item's pose in the world, given the link frames' world poses.
  static Pose Place(const Item& item, const std::vector<Pose>& frames);
  // Whether `local` (in the item's frame) lies within `pad` of the shape (a mesh: of its box).
  static bool Holds(const Item& item, const Vec3& local, double pad);
};

}  // namespace vantage
