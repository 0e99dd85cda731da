#pragma once
// Meshes from files (OBJ, STL, glTF, ... whatever assimp reads), flattened to one triangle mesh.
#include <string>

#include "engine/triangle_mesh.hpp"

namespace adit {

// Throws InputError naming the file when it is missing, unreadable or has no triangles.
TriangleMesh loadMeshFile(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace adit
