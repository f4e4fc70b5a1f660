// Objects by name: the Stanford meshes from Debian's libcgal-demo (fetched by scripts/setup into
// the mesh cache) and procedural ones; anything else is a mesh file path.
#pragma once

#include <string>
#include <vector>

#include "vantage/sim/mesh.h"

namespace vantage::sim {

// $VANTAGE_MESH_DIR, else $XDG_CACHE_HOME/vantage/meshes, else ~/.cache/vantage/meshes.
std::string MeshCacheDir();

// bunny, armadillo, dragon (cached files), sphere, box, torus, cup (generated).
std::vector<std::string> ObjectNames();

// The object `name_or_path`, centred and scaled to `longest_side` metres.
StatusOr<Mesh> LoadObject(const std::string& name_or_path, double longest_side);

}  // namespace vantage::sim
