// Triangle meshes: loading (Assimp), normalising, and procedural test objects.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "vantage/geometry.h"
#include "vantage/status.h"

namespace vantage::sim {

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices

  Box Bounds() const;
  double Area() const;
};

// PLY (ASCII and binary), OBJ, OFF, STL and the other formats Assimp reads. All meshes of the
// file are merged, node transforms applied. not_found for a missing file, invalid_argument for
// an unreadable one or one without triangles.
StatusOr<Mesh> LoadMesh(const std::string& path);

// Moves the bounding box centre to the origin (if `centre`) and scales the longest side of the
// bounding box to `longest_side` (if > 0).
void Normalize(Mesh* mesh, double longest_side, bool centre = true);

// Procedural objects, centred at the origin, outward-facing triangles.
Mesh MakeSphere(double radius, int subdivisions = 3);  // an icosphere
Mesh MakeBox(const Vec3& size);
Mesh MakeTorus(double major_radius, double minor_radius, int major_segments = 48,
               int minor_segments = 24);
// An open cup: a cylindrical wall of the given thickness and a bottom; the opening faces +z.
Mesh MakeCup(double radius, double height, double wall, int segments = 48);
// A square in the plane z = 0 facing +z, side `size`.
Mesh MakePlane(double size);

}  // namespace vantage::sim
