#include "vantage/sim/objects.h"

#include <cstdlib>

namespace vantage::sim {
namespace {

// Files that scripts/setup extracts from libcgal-demo's data.tar.gz.
struct CachedMesh {
  const char* name;
  const char* file;
};
// The Stanford three, then the benchmark's objects: most of them hard for a planner (cavities,
// holes, handles, thin parts, self-occlusion).
constexpr CachedMesh kCachedMeshes[] = {
    {"bunny", "bunny00.off"},
    {"armadillo", "armadillo.off"},
    {"dragon", "ChineseDragon-10kv.off"},
    {"knot", "knot.off"},
    {"knot2", "knot2.off"},
    {"spool", "spool.off"},
    {"pipe", "pipe.off"},
    {"helmet", "helmet.off"},
    {"handle", "handle.off"},
    {"cheese", "cheese.off"},
    {"shark_part", "mech-holes-shark.off"},
    {"pinion", "pinion.off"},
    {"rotor", "rotor.off"},
    {"coupling", "couplingdown.off"},
    {"cactus", "cactus.off"},
    {"dragknob", "dragknob.off"},
    {"anchor", "anchor.off"},
    {"joint", "joint.off"},
    {"part", "part.off"},
    {"three_holes", "double-torus-3-holes.off"},
    {"turbine", "turbine.off"},
    {"mushroom", "mushroom.off"},
    {"open_cube", "open_cube.off"},
    {"fandisk", "fandisk.off"},
    {"hand", "hand.off"},
    {"tripod", "tripod.off"}};

}  // namespace

std::string MeshCacheDir() {
  if (const char* dir = std::getenv("VANTAGE_MESH_DIR"); dir && *dir) return dir;
  if (const char* cache = std::getenv("XDG_CACHE_HOME"); cache && *cache) {
    return std::string(cache) + "/vantage/meshes";
  }
  const char* home = std::getenv("HOME");
  return std::string(home && *home ? home : "/tmp") + "/.cache/vantage/meshes";
}

std::vector<std::string> ObjectNames() {
  std::vector<std::string> names;
  for (const CachedMesh& cached : kCachedMeshes) names.push_back(cached.name);
  for (const char* generated : {"sphere", "box", "torus", "cup"}) names.push_back(generated);
  return names;
}

StatusOr<Mesh> LoadObject(const std::string& name_or_path, double longest_side) {
  Mesh mesh;
  if (name_or_path == "sphere") {
    mesh = MakeSphere(0.5, 4);
  } else if (name_or_path == "box") {
    mesh = MakeBox(Vec3(1.0, 0.7, 0.5));
  } else if (name_or_path == "torus") {
    mesh = MakeTorus(0.35, 0.15);
  } else if (name_or_path == "cup") {
    mesh = MakeCup(0.3, 0.8, 0.04);
  } else {
    std::string path = name_or_path;
    for (const CachedMesh& cached : kCachedMeshes) {
      if (name_or_path == cached.name) {
        path = MeshCacheDir() + "/" + cached.file;
        StatusOr<Mesh> loaded = LoadMesh(path);
        if (!loaded.ok() && loaded.status().code() == StatusCode::kNotFound) {
          return Status::NotFound("object '" + name_or_path + "' is not in the mesh cache (" +
                                  path + "); scripts/setup puts it there");
        }
        if (!loaded.ok()) return loaded.status();
        mesh = std::move(*loaded);
        break;
      }
    }
    if (mesh.triangles.empty()) {
      StatusOr<Mesh> loaded = LoadMesh(path);
      if (!loaded.ok()) return loaded.status();
      mesh = std::move(*loaded);
    }
  }
  Normalize(&mesh, longest_side, /*centre=*/true);
  return mesh;
}

}  // namespace vantage::sim
