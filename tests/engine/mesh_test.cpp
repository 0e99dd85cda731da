#include "engine/mesh.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"

using namespace adit;
namespace fs = std::filesystem;

namespace {
fs::path tmpFile(const std::string& name, const std::string& content) {
  const fs::path p = fs::temp_directory_path() / ("adit_mesh_test_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(p, std::ios::binary) << content;
  return p;
}
const char* kObjQuad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
}  // namespace

TEST(Mesh, LoadsObjAndTriangulates) {
  const TriangleMesh m = loadMeshFile(tmpFile("quad.obj", kObjQuad).string());
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.vertices.size(), 4u);
}

TEST(Mesh, AppliesTheScale) {
  const TriangleMesh m = loadMeshFile(tmpFile("quad2.obj", kObjQuad).string(), Eigen::Vector3d(2, 3, 1));
  double xmax = 0, ymax = 0;
  for (const auto& v : m.vertices) xmax = std::max(xmax, v.x()), ymax = std::max(ymax, v.y());
  EXPECT_DOUBLE_EQ(xmax, 2.0);
  EXPECT_DOUBLE_EQ(ymax, 3.0);
}

TEST(Mesh, LoadsAsciiStl) {
  const std::string stl =
      "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n"
      "endsolid t\n";
  EXPECT_EQ(loadMeshFile(tmpFile("tri.stl", stl).string()).triangles.size(), 1u);
}

TEST(Mesh, LoadsGltfWithAnEmbeddedBuffer) {
  // One triangle: 3 float positions (36 bytes) then 3 ushort indices (6 bytes, padded to 8).
  const std::string gltf = R"({"asset":{"version":"2.0"},"scenes":[{"nodes":[0]}],"scene":0,"nodes":[{"mesh":0}],
    "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
    "buffers":[{"byteLength":44,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAABAAIAAAA="}],
    "bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":6}],
    "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
                 {"bufferView":1,"componentType":5123,"count":3,"type":"SCALAR"}]})";
  const TriangleMesh m = loadMeshFile(tmpFile("tri.gltf", gltf).string());
  EXPECT_EQ(m.triangles.size(), 1u);
}

TEST(Mesh, MissingFileIsAnInputErrorNamingIt) {
  try {
    loadMeshFile("/nonexistent/forklift.obj");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/forklift.obj"), std::string::npos);
  }
}

TEST(Mesh, CorruptFileIsAnInputError) {
  EXPECT_THROW(loadMeshFile(tmpFile("bad.obj", "this is not a mesh\n\x01\x02").string()), InputError);
  EXPECT_THROW(loadMeshFile(tmpFile("bad.stl", "solid x\nfacet garbage\n").string()), InputError);
}
