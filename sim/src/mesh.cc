#include "vantage/sim/mesh.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <map>

namespace vantage::sim {

Box Mesh::Bounds() const {
  Box box{Vec3::Constant(std::numeric_limits<double>::infinity()),
          Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (const Eigen::Vector3f& v : vertices) {
    box.min = box.min.cwiseMin(v.cast<double>());
    box.max = box.max.cwiseMax(v.cast<double>());
  }
  return box;
}

double Mesh::Area() const {
  double area = 0;
  for (const Eigen::Vector3i& t : triangles) {
    const Vec3 a = vertices[t[0]].cast<double>();
    area +=
        0.5 * (vertices[t[1]].cast<double>() - a).cross(vertices[t[2]].cast<double>() - a).norm();
  }
  return area;
}

namespace {

void AppendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, Mesh* mesh) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& part = *scene.mMeshes[node.mMeshes[m]];
    const int offset = int(mesh->vertices.size());
    for (unsigned v = 0; v < part.mNumVertices; ++v) {
      const aiVector3D p = transform * part.mVertices[v];
      mesh->vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < part.mNumFaces; ++f) {
      const aiFace& face = part.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      mesh->triangles.emplace_back(offset + int(face.mIndices[0]), offset + int(face.mIndices[1]),
                                   offset + int(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) {
    AppendNode(scene, *node.mChildren[c], transform, mesh);
  }
}

}  // namespace

StatusOr<Mesh> LoadMesh(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) {
    return Status::NotFound("mesh file " + path + " does not exist");
  }
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    return Status::InvalidArgument("cannot read mesh " + path + ": " + importer.GetErrorString());
  }
  Mesh mesh;
  AppendNode(*scene, *scene->mRootNode, aiMatrix4x4(), &mesh);
  if (mesh.triangles.empty()) {
    return Status::InvalidArgument("mesh " + path + " has no triangles");
  }
  return mesh;
}

void Normalize(Mesh* mesh, double longest_side, bool centre) {
  const Box bounds = mesh->Bounds();
  const Eigen::Vector3f shift =
      centre ? Eigen::Vector3f(bounds.Center().cast<float>()) : Eigen::Vector3f::Zero();
  const double extent = bounds.Size().maxCoeff();
  const float scale = (longest_side > 0 && extent > 0) ? float(longest_side / extent) : 1.0f;
  for (Eigen::Vector3f& v : mesh->vertices) v = (v - shift) * scale;
}

Mesh MakeSphere(double radius, int subdivisions) {
  // An icosahedron, each triangle split in four `subdivisions` times, pushed onto the sphere.
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                              {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                              {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<Eigen::Vector3i> faces = {
      {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& p : points) p.normalize();
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    const auto midpoint = [&](int a, int b) {
      const std::pair<int, int> edge(std::min(a, b), std::max(a, b));
      const auto it = midpoints.find(edge);
      if (it != midpoints.end()) return it->second;
      points.push_back((points[a] + points[b]).normalized());
      return midpoints[edge] = int(points.size()) - 1;
    };
    std::vector<Eigen::Vector3i> finer;
    for (const Eigen::Vector3i& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.emplace_back(f[0], ab, ca);
      finer.emplace_back(f[1], bc, ab);
      finer.emplace_back(f[2], ca, bc);
      finer.emplace_back(ab, bc, ca);
    }
    faces = std::move(finer);
  }
  Mesh mesh;
  for (const Vec3& p : points) mesh.vertices.push_back((radius * p).cast<float>());
  mesh.triangles = std::move(faces);
  return mesh;
}

Mesh MakeBox(const Vec3& size) {
  Mesh mesh;
  const Vec3 h = 0.5 * size;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(float((i & 1) ? h.x() : -h.x()), float((i & 2) ? h.y() : -h.y()),
                               float((i & 4) ? h.z() : -h.z()));
  }
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

namespace {

// A closed surface of revolution around z from a profile of (radius, z) points; consecutive
// profile points make a band of quads.
void AddRevolution(const std::vector<std::pair<double, double>>& profile, int segments,
                   bool closed_profile, Mesh* mesh) {
  const int offset = int(mesh->vertices.size());
  const int rings = int(profile.size());
  for (int s = 0; s < segments; ++s) {
    const double angle = 2 * M_PI * s / segments;
    for (const auto& [r, z] : profile) {
      mesh->vertices.emplace_back(float(r * std::cos(angle)), float(r * std::sin(angle)), float(z));
    }
  }
  const int bands = closed_profile ? rings : rings - 1;
  for (int s = 0; s < segments; ++s) {
    const int next = (s + 1) % segments;
    for (int p = 0; p < bands; ++p) {
      const int q = (p + 1) % rings;
      const int a = offset + s * rings + p, b = offset + next * rings + p;
      const int c = offset + next * rings + q, d = offset + s * rings + q;
      mesh->triangles.emplace_back(a, b, c);
      mesh->triangles.emplace_back(a, c, d);
    }
  }
}

}  // namespace

Mesh MakeTorus(double major_radius, double minor_radius, int major_segments, int minor_segments) {
  std::vector<std::pair<double, double>> profile;
  for (int i = 0; i < minor_segments; ++i) {
    const double a = 2 * M_PI * i / minor_segments;
    profile.emplace_back(major_radius + minor_radius * std::cos(a), minor_radius * std::sin(a));
  }
  Mesh mesh;
  AddRevolution(profile, major_segments, /*closed_profile=*/true, &mesh);
  return mesh;
}

Mesh MakeCup(double radius, double height, double wall, int segments) {
  // The profile runs from the bottom centre out, up the outside, over the rim, down the inside
  // and back to the centre of the inner bottom.
  const double inner = radius - wall;
  const double bottom = -0.5 * height, top = 0.5 * height;
  const std::vector<std::pair<double, double>> profile = {
      {1e-6, bottom}, {radius, bottom},       {radius, top},
      {inner, top},   {inner, bottom + wall}, {1e-6, bottom + wall}};
  Mesh mesh;
  AddRevolution(profile, segments, /*closed_profile=*/false, &mesh);
  return mesh;
}

Mesh MakePlane(double size) {
  Mesh mesh;
  const float h = float(0.5 * size);
  mesh.vertices = {{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

}  // namespace vantage::sim
