// An arm's links as FCL geometry: the URDF's shapes (meshes read with Assimp) and stand-in
// capsules for links without any.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "navigation/link_geometry.h"

namespace vantage {
namespace {

using Item = LinkBody::Shapes::Item;

// A mesh URI as a file: a path, file://path, or package://name/rest found under an entry of
// ROS_PACKAGE_PATH. Empty when there is none.
std::string MeshFile(const std::string& uri) {
  const std::string file_scheme = "file://", package_scheme = "package://";
  if (uri.rfind(file_scheme, 0) == 0) return uri.substr(file_scheme.size());
  if (uri.rfind(package_scheme, 0) != 0) return uri;
  const char* roots = std::getenv("ROS_PACKAGE_PATH");
  std::istringstream entries(roots != nullptr ? roots : "");
  const std::string relative = uri.substr(package_scheme.size());
  for (std::string root; std::getline(entries, root, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(root) / relative;
    std::error_code error;
    if (!root.empty() && std::filesystem::exists(candidate, error)) return candidate.string();
  }
  return "";
}

Status LoadMesh(const LinkShape& shape, const std::string& link, Item* item) {
  const std::string what = "link '" + link + "': mesh '" + shape.mesh.substr(0, 200) + "'";
  const std::string file = MeshFile(shape.mesh);
  if (file.empty()) {
    return Status::InvalidArgument(what +
                                   " is not found (package:// is looked up in "
                                   "ROS_PACKAGE_PATH; or give a path or file://)");
  }
  Assimp::Importer importer;
  const aiScene* scene =
      importer.ReadFile(file, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                  aiProcess_PreTransformVertices);
  if (scene == nullptr || scene->mNumMeshes == 0) {
    return Status::InvalidArgument(what + " does not load: " + importer.GetErrorString());
  }
  std::vector<fcl::Vector3d> points;
  std::vector<fcl::Triangle> triangles;
  Vec3 low = Vec3::Constant(1e300), high = Vec3::Constant(-1e300);
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    const std::size_t base = points.size();
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D& p = mesh.mVertices[v];
      points.emplace_back(p.x * shape.size.x(), p.y * shape.size.y(), p.z * shape.size.z());
      low = low.cwiseMin(points.back());
      high = high.cwiseMax(points.back());
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;
      triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1],
                             base + face.mIndices[2]);
    }
  }
  if (triangles.empty()) return Status::InvalidArgument(what + " has no triangles");
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel();
  model->addSubModel(points, triangles);
  model->endModel();
  item->geometry = model;
  item->mesh_centre = 0.5 * (low + high);
  item->half = 0.5 * (high - low);
  return Status::Ok();
}

Status MakeItem(const LinkShape& shape, const std::string& link, Item* item) {
  item->link = link;
  item->type = shape.type;
  item->frame = shape.frame;
  item->origin = shape.origin;
  switch (shape.type) {
    case LinkShape::Type::kBox:
      item->half = 0.5 * shape.size;
      item->geometry = std::make_shared<fcl::Boxd>(shape.size);
      return Status::Ok();
    case LinkShape::Type::kSphere:
      item->radius = shape.radius;
      item->geometry = std::make_shared<fcl::Sphered>(shape.radius);
      return Status::Ok();
    case LinkShape::Type::kCylinder:
      item->radius = shape.radius;
      item->half_length = 0.5 * shape.length;
      item->geometry = std::make_shared<fcl::Cylinderd>(shape.radius, shape.length);
      return Status::Ok();
    case LinkShape::Type::kMesh:
      return LoadMesh(shape, link, item);
  }
  return Status::Internal("a link shape of no known type");
}

// The farthest point of the item from its own frame's origin.
double Extent(const Item& item) {
  switch (item.type) {
    case LinkShape::Type::kBox:
      return item.origin.translation().norm() + item.half.norm();
    case LinkShape::Type::kMesh:
      return (item.origin * item.mesh_centre).norm() + item.half.norm();
    default:
      return item.origin.translation().norm() + std::hypot(item.radius, item.half_length);
  }
}

}  // namespace

LinkBody::~LinkBody() = default;

std::size_t LinkBody::shape_count() const { return shapes_->items.size(); }

StatusOr<std::shared_ptr<const LinkBody>> LinkBody::Make(std::shared_ptr<const Robot> shared,
                                                         double link_radius) {
  const Robot& robot = *shared;
  const RobotLinks* links = robot.Links();
  if (links == nullptr || links->frames.empty()) {
    return Status::FailedPrecondition(robot.name() + " has no links to check");
  }
  std::shared_ptr<LinkBody> body(new LinkBody());
  body->robot_ = std::move(shared);
  body->shapes_ = std::make_unique<Shapes>();
  std::vector<bool> shaped(links->frames.size(), false);
  for (const LinkShape& shape : links->shapes) {
    Item item;
    VANTAGE_RETURN_IF_ERROR(MakeItem(shape, links->frames[shape.frame], &item));
    shaped[shape.frame] = true;
    body->shapes_->items.push_back(std::move(item));
  }
  // The frames are fixed apart along the chain (every joint turns about an axis through a frame's
  // origin), so one state gives every distance; the last frame is the optical frame.
  const std::vector<StateVariable> variables = robot.StateSpace();
  RobotState middle;
  for (const StateVariable& v : variables) middle.push_back(v.wraps ? 0.0 : 0.5 * (v.min + v.max));
  const std::vector<Pose> frames = robot.LinkFrames(middle);
  double chain = 0, extent = 0;
  for (std::size_t f = 0; f + 1 < frames.size(); ++f) {
    const double length = (frames[f + 1].translation() - frames[f].translation()).norm();
    chain += length;
    if (shaped[f] || length < 1e-3) continue;
    Item capsule;
    capsule.link = links->frames[f];
    capsule.capsule = true;
    capsule.frame = f;
    capsule.radius = link_radius;
    capsule.half_length = 0.5 * length;
    capsule.geometry = std::make_shared<fcl::Capsuled>(link_radius, length);
    body->shapes_->items.push_back(std::move(capsule));
  }
  for (const Item& item : body->shapes_->items) {
    extent = std::max(extent, item.capsule ? item.radius : Extent(item));
  }
  body->reach_ = chain + extent;
  return std::shared_ptr<const LinkBody>(std::move(body));
}

Pose LinkBody::Shapes::Place(const Item& item, const std::vector<Pose>& frames) {
  if (!item.capsule) return frames[item.frame] * item.origin;
  // Centred between the two frames' origins, its z from one to the other.
  const Vec3 a = frames[item.frame].translation(), b = frames[item.frame + 1].translation();
  Pose pose = Pose::Identity();
  pose.translation() = 0.5 * (a + b);
  pose.linear() = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), b - a).toRotationMatrix();
  return pose;
}

bool LinkBody::Shapes::Holds(const Item& item, const Vec3& local, double pad) {
  if (item.capsule) {
    const double z = std::clamp(local.z(), -item.half_length, item.half_length);
    return (local - Vec3(0, 0, z)).norm() <= item.radius + pad;
  }
  switch (item.type) {
    case LinkShape::Type::kBox:
      return (local.cwiseAbs() - item.half).maxCoeff() <= pad;
    case LinkShape::Type::kSphere:
      return local.norm() <= item.radius + pad;
    case LinkShape::Type::kCylinder:
      return std::abs(local.z()) <= item.half_length + pad &&
             local.head<2>().norm() <= item.radius + pad;
    case LinkShape::Type::kMesh:
      return ((local - item.mesh_centre).cwiseAbs() - item.half).maxCoeff() <= pad;
  }
  return false;
}

}  // namespace vantage
