#include "vantage/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace vantage {

bool Box::ClipRay(const Vec3& origin, const Vec3& direction, double* t_min, double* t_max) const {
  double lo = *t_min;
  double hi = *t_max;
  for (int axis = 0; axis < 3; ++axis) {
    if (direction[axis] == 0.0) {
      if (origin[axis] < min[axis] || origin[axis] > max[axis]) return false;
      continue;
    }
    const double inv = 1.0 / direction[axis];
    double t0 = (min[axis] - origin[axis]) * inv;
    double t1 = (max[axis] - origin[axis]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
    if (lo > hi) return false;
  }
  *t_min = lo;
  *t_max = hi;
  return true;
}

Status ValidateFinite(const Vec3& v, const std::string& field) {
  if (!v.allFinite()) {
    std::ostringstream message;
    message << field << " must be finite, got (" << v.x() << ", " << v.y() << ", " << v.z() << ")";
    return Status::InvalidArgument(message.str());
  }
  return Status::Ok();
}

Status ValidateRigidPose(const Pose& pose, const std::string& field) {
  if (!pose.matrix().allFinite()) return Status::InvalidArgument(field + " must be finite");
  const Eigen::Matrix3d r = pose.linear();
  if (!(r * r.transpose()).isIdentity(1e-6) || r.determinant() < 0) {
    return Status::InvalidArgument(field + " must be a rigid transform");
  }
  return Status::Ok();
}

Status ValidateBox(const Box& box, const std::string& field) {
  VANTAGE_RETURN_IF_ERROR(ValidateFinite(box.min, field + ".min"));
  VANTAGE_RETURN_IF_ERROR(ValidateFinite(box.max, field + ".max"));
  static const char* kAxis[] = {"x", "y", "z"};
  for (int axis = 0; axis < 3; ++axis) {
    if (box.min[axis] > box.max[axis]) {
      std::ostringstream message;
      message << field << ".min." << kAxis[axis] << " (" << box.min[axis]
              << ") must be <= " << field << ".max." << kAxis[axis] << " (" << box.max[axis] << ")";
      return Status::InvalidArgument(message.str());
    }
  }
  return Status::Ok();
}

Pose MakePose(const Vec3& position, const Eigen::Quaterniond& orientation) {
  Pose pose = Pose::Identity();
  pose.linear() = orientation.normalized().toRotationMatrix();
  pose.translation() = position;
  return pose;
}

Pose LookAt(const Vec3& eye, const Vec3& target) {
  const Vec3 z = (target - eye).normalized();
  Vec3 up = Vec3::UnitZ();
  if (std::abs(z.dot(up)) > 1.0 - 1e-9) up = Vec3::UnitY();
  // Image rows run down (y), so x = z cross up points right in the image.
  const Vec3 x = z.cross(up).normalized();
  const Vec3 y = z.cross(x);
  Pose pose = Pose::Identity();
  pose.linear().col(0) = x;
  pose.linear().col(1) = y;
  pose.linear().col(2) = z;
  pose.translation() = eye;
  return pose;
}

std::vector<Vec3> FibonacciDirections(std::int64_t count, double min_z) {
  const double golden_angle = M_PI * (3.0 - std::sqrt(5.0));
  std::vector<Vec3> directions;
  directions.reserve(std::size_t(std::max<std::int64_t>(count, 0)));
  for (std::int64_t i = 0; i < count; ++i) {
    const double z = 1.0 - (double(i) + 0.5) / double(count) * (1.0 - min_z);
    const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * double(i);
    directions.emplace_back(ring * std::cos(phi), ring * std::sin(phi), z);
  }
  return directions;
}

}  // namespace vantage
