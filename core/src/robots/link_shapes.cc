#include "robots/link_shapes.h"

#include <cmath>
#include <set>

namespace vantage::robots {
namespace {

Pose FromUrdf(const urdf::Pose& pose) {
  Pose result = Pose::Identity();
  result.translation() = Vec3(pose.position.x, pose.position.y, pose.position.z);
  result.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return result;
}

bool Positive(double value) { return std::isfinite(value) && value > 0; }

Status ShapeOf(const urdf::Collision& collision, const std::string& at, LinkShape* shape) {
  if (!collision.geometry) return Status::InvalidArgument(at + " has no geometry");
  const urdf::Geometry& geometry = *collision.geometry;
  switch (geometry.type) {
    case urdf::Geometry::BOX: {
      const urdf::Vector3& dim = static_cast<const urdf::Box&>(geometry).dim;
      shape->type = LinkShape::Type::kBox;
      shape->size = Vec3(dim.x, dim.y, dim.z);
      if (!Positive(dim.x) || !Positive(dim.y) || !Positive(dim.z)) {
        return Status::InvalidArgument(at + ": a box's size must be > 0");
      }
      return Status::Ok();
    }
    case urdf::Geometry::SPHERE:
      shape->type = LinkShape::Type::kSphere;
      shape->radius = static_cast<const urdf::Sphere&>(geometry).radius;
      if (!Positive(shape->radius)) return Status::InvalidArgument(at + ": radius must be > 0");
      return Status::Ok();
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(geometry);
      shape->type = LinkShape::Type::kCylinder;
      shape->radius = cylinder.radius;
      shape->length = cylinder.length;
      if (!Positive(shape->radius) || !Positive(shape->length)) {
        return Status::InvalidArgument(at + ": a cylinder's radius and length must be > 0");
      }
      return Status::Ok();
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(geometry);
      shape->type = LinkShape::Type::kMesh;
      shape->mesh = mesh.filename;
      shape->size = Vec3(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      if (!Positive(mesh.scale.x) || !Positive(mesh.scale.y) || !Positive(mesh.scale.z)) {
        return Status::InvalidArgument(at + ": a mesh's scale must be > 0");
      }
      return Status::Ok();
    }
  }
  return Status::InvalidArgument(at + " has a geometry of unknown type");
}

Status AddShapesOf(const urdf::Link& link, std::size_t frame, const Pose& in_frame,
                   const std::string& field, std::vector<LinkShape>* shapes) {
  for (std::size_t i = 0; i < link.collision_array.size(); ++i) {
    if (!link.collision_array[i]) continue;
    const std::string at =
        field + ".urdf: link '" + link.name + "' collision[" + std::to_string(i) + "]";
    LinkShape shape;
    shape.frame = frame;
    VANTAGE_RETURN_IF_ERROR(ShapeOf(*link.collision_array[i], at, &shape));
    shape.origin = in_frame * FromUrdf(link.collision_array[i]->origin);
    shapes->push_back(std::move(shape));
  }
  return Status::Ok();
}

// The link's shapes, and those of the links fixed below it that are not chain frames themselves.
Status AddFixedSubtree(const urdf::Link& link, std::size_t frame, const Pose& in_frame,
                       const std::set<std::string>& chain, const std::string& field,
                       std::vector<LinkShape>* shapes, int depth) {
  if (depth > 64) return Status::InvalidArgument(field + ".urdf: fixed links nest too deep");
  VANTAGE_RETURN_IF_ERROR(AddShapesOf(link, frame, in_frame, field, shapes));
  for (const urdf::JointSharedPtr& joint : link.child_joints) {
    if (!joint || joint->type != urdf::Joint::FIXED || chain.count(joint->child_link_name)) {
      continue;
    }
    for (const urdf::LinkSharedPtr& below : link.child_links) {
      if (!below || below->name != joint->child_link_name) continue;
      VANTAGE_RETURN_IF_ERROR(AddFixedSubtree(
          *below, frame, in_frame * FromUrdf(joint->parent_to_joint_origin_transform), chain, field,
          shapes, depth + 1));
    }
  }
  return Status::Ok();
}

}  // namespace

Status AddUrdfShapes(const urdf::ModelInterface& model, const std::string& field,
                     RobotLinks* links) {
  const std::set<std::string> chain(links->frames.begin(), links->frames.end());
  for (std::size_t frame = 0; frame < links->frames.size(); ++frame) {
    const urdf::LinkConstSharedPtr link = model.getLink(links->frames[frame]);
    if (!link) continue;
    VANTAGE_RETURN_IF_ERROR(
        AddFixedSubtree(*link, frame, Pose::Identity(), chain, field, &links->shapes, 0));
  }
  return Status::Ok();
}

}  // namespace vantage::robots
