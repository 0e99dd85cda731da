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

namespace {
// A binary PLY of quads, cut at `fraction` of its bytes: assimp 5.2 crashes on it.
std::string cutBinaryPly(double fraction) {
  const int n = 100;
  std::string s = "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(n) +
                  "\nproperty float x\nproperty float y\nproperty float z\nelement face " + std::to_string(n - 11) +
                  "\nproperty list uchar int vertex_indices\nend_header\n";
  for (int i = 0; i < n; ++i) {
    const float p[3] = {static_cast<float>(i % 10), static_cast<float>(i / 10), 0.f};
    s.append(reinterpret_cast<const char*>(p), sizeof p);
  }
  for (int i = 0; i < n - 11; ++i) {
    s.push_back(4);
    const std::int32_t q[4] = {i, i + 1, i + 11, i + 10};
    s.append(reinterpret_cast<const char*>(q), sizeof q);
  }
  return s.substr(0, static_cast<std::size_t>(s.size() * fraction));
}
}  // namespace

// The importer runs in a child process: a file that makes it crash is an InputError naming
// the file, and this process goes on.
TEST(Mesh, AFileThatCrashesTheImporterIsAnInputError) {
  for (double f : {0.5, 0.9}) {
    const std::string path = tmpFile("cut" + std::to_string(f) + ".ply", cutBinaryPly(f)).string();
    try {
      loadMeshFile(path);
      ADD_FAILURE() << "a cut PLY loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path + ": the importer (assimp) crashed reading it"), std::string::npos)
          << e.what();
    }
  }
  EXPECT_EQ(loadMeshFile(tmpFile("whole.ply", cutBinaryPly(1.0)).string()).triangles.size(), 2u * 89u);
}

TEST(Mesh, EachFileIsParsedOncePerProcessUntilItChanges) {
  const std::string path = tmpFile("once.obj", kObjQuad).string();
  const int before = meshImports();
  const TriangleMesh a = loadMeshFile(path), b = loadMeshFile(path, Eigen::Vector3d(2, 2, 2));
  EXPECT_EQ(meshImports(), before + 1);
  EXPECT_EQ(b.vertices[1].x(), 2 * a.vertices[1].x());  // the scale is applied per call
  std::ofstream(path, std::ios::app) << "v 0 0 1\nf 1 2 5\n";
  fs::last_write_time(path, fs::last_write_time(path) + std::chrono::seconds(2));
  EXPECT_EQ(loadMeshFile(path).triangles.size(), 3u);
  EXPECT_EQ(meshImports(), before + 2);
}
