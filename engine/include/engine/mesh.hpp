#pragma once
// Meshes from files (OBJ, STL, glTF, ... whatever assimp reads), flattened to one triangle mesh.
#include <string>

#include "engine/triangle_mesh.hpp"

namespace adit {

// Throws InputError naming the file when it is missing, unreadable, has no triangles or
// makes the importer crash (it runs in a child process). Each file is parsed once per
// process (again only when its size or modification time changes), then scaled per call.
TriangleMesh loadMeshFile(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());
// How many files this process has parsed (for tests of the cache).
int meshImports();

}  // namespace adit
