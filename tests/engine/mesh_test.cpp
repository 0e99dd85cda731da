#include "engine/mesh.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "engine/errors.hpp"
#include "../support/temp_file.hpp"

using namespace adit;
namespace fs = std::filesystem;

namespace {
fs::path tmpFile(const std::string& name, const std::string& content) { return test::tempFile(name, content); }
const char* kObjQuad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
}  // namespace

TEST(Mesh, LoadsObjAndTriangulates) {
  const TriangleMesh m = loadMeshFile(tmpFile("quad.obj", kObjQuad).string());
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.vertices.size(), 4u);
}

TEST(Mesh, AppliesTheScale) {
  const TriangleMesh m =
      loadMeshFile(tmpFile("quad2.obj", kObjQuad).string(), MeshFrame{MeshUp::File, Eigen::Vector3d(2, 3, 1)});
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
// Loading path is the InputError that names it and says the importer crashed.
void expectImporterCrash(const std::string& path) {
  try {
    loadMeshFile(path);
    ADD_FAILURE() << "a cut PLY loaded: " << path;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": the importer (assimp) crashed reading it"), std::string::npos)
        << e.what();
  }
}
}  // namespace

// The importer runs in a child process: a file that makes it crash is an InputError naming
// the file, and this process goes on.
TEST(Mesh, AFileThatCrashesTheImporterIsAnInputError) {
  for (double f : {0.5, 0.9}) {
    expectImporterCrash(tmpFile("cut" + std::to_string(f) + ".ply", cutBinaryPly(f)).string());
  }
  EXPECT_EQ(loadMeshFile(tmpFile("whole.ply", cutBinaryPly(1.0)).string()).triangles.size(), 2u * 89u);
}

TEST(Mesh, EachFileIsParsedOncePerProcessUntilItChanges) {
  const std::string path = tmpFile("once.obj", kObjQuad).string();
  const int before = meshImports();
  const TriangleMesh a = loadMeshFile(path), b = loadMeshFile(path, MeshFrame{MeshUp::File, Eigen::Vector3d(2, 2, 2)});
  EXPECT_EQ(meshImports(), before + 1);
  EXPECT_EQ(b.vertices[1].x(), 2 * a.vertices[1].x());  // the scale is applied per call
  std::ofstream(path, std::ios::app) << "v 0 0 1\nf 1 2 5\n";
  fs::last_write_time(path, fs::last_write_time(path) + std::chrono::seconds(2));
  EXPECT_EQ(loadMeshFile(path).triangles.size(), 3u);
  EXPECT_EQ(meshImports(), before + 2);
}

// A scene's files are parsed together in one child: after the preload, loading them parses
// nothing more and gives what a load of its own gives. A file that crashes the importer part
// way leaves the files before it parsed and itself to loadMeshFile, which reports it as ever.
TEST(Mesh, PreloadedFilesAreParsedTogetherAndLoadAsAlone) {
  const std::string a = tmpFile("pre_a.obj", kObjQuad).string();
  const std::string b = tmpFile("pre_b.ply", cutBinaryPly(1.0)).string();
  const std::string cut = tmpFile("pre_cut.ply", cutBinaryPly(0.5)).string();
  const std::string c = tmpFile("pre_c.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n").string();
  const int before = meshImports();
  preloadMeshFiles({a, "", b, a, "/nonexistent/x.obj"});  // the empty, repeated and missing are skipped
  EXPECT_EQ(meshImports(), before + 2);
  EXPECT_EQ(loadMeshFile(a).triangles.size(), 2u);
  EXPECT_EQ(loadMeshFile(b).triangles.size(), 2u * 89u);
  EXPECT_EQ(meshImports(), before + 2);  // both from the cache

  const std::string d = tmpFile("pre_d.obj", kObjQuad).string();
  preloadMeshFiles({d, cut, c});
  EXPECT_EQ(meshImports(), before + 5);
  EXPECT_EQ(loadMeshFile(d).vertices, loadMeshFile(a).vertices);
  EXPECT_EQ(meshImports(), before + 5);  // d was parsed before the crash
  EXPECT_EQ(loadMeshFile(c).triangles.size(), 1u);
  EXPECT_EQ(meshImports(), before + 6);  // c was not: the importer had crashed
  expectImporterCrash(cut);
}

namespace {

// The extents of a mesh along adit's x, y, z.
Eigen::Vector3d extents(const TriangleMesh& m) {
  Eigen::Vector3d lo = m.vertices[0], hi = m.vertices[0];
  for (const Eigen::Vector3d& v : m.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return hi - lo;
}

std::string fixture(const std::string& name) { return std::string(ADIT_SOURCE_DIR) + "/tests/engine/meshes/" + name; }

void expectExtents(const std::string& name, const Eigen::Vector3d& want, const MeshFrame& f = {}) {
  const Eigen::Vector3d got = extents(loadMeshFile(fixture(name), f));
  EXPECT_TRUE(got.isApprox(want, 1e-6)) << name << ": got " << got.transpose() << ", want " << want.transpose();
}

}  // namespace

// Issue 15 item 14: one box, 1 m wide (x), 2 m deep (y), 3 m tall, written by each format's
// convention, stands 3 m tall in adit. The files (tests/engine/meshes/) were written by
// hand (Collada, glTF) and by assimp's exporters (3DS, FBX, the FBX settings then edited).
TEST(Mesh, TheFilesUpAxisAndUnitAreHonoured) {
  expectExtents("box_zup.dae", {1, 2, 3});              // <up_axis>Z_UP</up_axis>
  expectExtents("box_zup_cm.dae", {0.01, 0.02, 0.03});  // and <unit meter="0.01">
  expectExtents("box_yup.dae", {1, 3, 2});              // the same numbers read y-up: 2 m tall
  expectExtents("box.gltf", {1, 3, 2});                 // glTF is y-up by its specification
  expectExtents("box.3ds", {1, 2, 3});                  // 3DS is z-up; assimp turns it to y, adit back
  expectExtents("box_zup_m.fbx", {1, 2, 3});            // GlobalSettings: UpAxis 2, UnitScaleFactor 100 (cm)
  expectExtents("box_yup_cm.fbx", {0.01, 0.03, 0.02});  // UpAxis 1, UnitScaleFactor 1: centimetres
  const MeshFileFacts f = meshFileFacts(fixture("box_zup_m.fbx"));
  EXPECT_EQ(f.up, MeshUp::PosZ);
  EXPECT_DOUBLE_EQ(f.metres_per_unit, 1.0);
  EXPECT_EQ(f.triangles, 12u);
  EXPECT_NE(f.format.find("FBX"), std::string::npos) << f.format;
}

// The scenario can say what the file does not (an OBJ from Blender is y-up) and tilt it.
// `up` names an axis of the coordinates as the importer gives them (box.obj: raw, z tall).
TEST(Mesh, UpRollAndPitchOverrideAndTurnTheFile) {
  expectExtents("box.obj", {1, 2, 3});
  expectExtents("box.obj", {1, 3, 2}, MeshFrame{MeshUp::PosY});  // told y: 2 m tall
  expectExtents("box.obj", {3, 2, 1}, MeshFrame{MeshUp::PosX});
  expectExtents("box.obj", {1, 2, 3}, MeshFrame{MeshUp::NegZ});  // upside down, same size
  // Scale applies in adit's axes after the up axis: 2x taller.
  expectExtents("box.obj", {1, 3, 4}, MeshFrame{MeshUp::PosY, Eigen::Vector3d(1, 1, 2)});
  // Pitch 90 deg about y lays the 3 m height along x; roll 90 deg about x lays it along y.
  expectExtents("box.obj", {3, 2, 1}, MeshFrame{MeshUp::File, Eigen::Vector3d::Ones(), 0.0, 90.0});
  expectExtents("box.obj", {1, 3, 2}, MeshFrame{MeshUp::File, Eigen::Vector3d::Ones(), 90.0, 0.0});
  // Right-handed: pitching +90 deg turns +x to -z (the box's x extent 0..1 goes to z 0..-1).
  const TriangleMesh m = loadMeshFile(fixture("box.obj"), MeshFrame{MeshUp::File, Eigen::Vector3d::Ones(), 0, 90});
  double min_z = 0.0;
  for (const Eigen::Vector3d& v : m.vertices) min_z = std::min(min_z, v.z());
  EXPECT_NEAR(min_z, -1.0, 1e-9);
}

// A file's own numbers are input too: a unit that is no length, or coordinates (raw, or by
// the unit and scale) past what contacts can resolve, are refused naming the file.
TEST(Mesh, AUnitOrCoordinatesBeyondPrecisionAreRefused) {
  for (const char* name : {"box_huge_unit.fbx", "box_negative_unit.fbx"}) {
    try {
      loadMeshFile(fixture(name));
      ADD_FAILURE() << name << " loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
  const std::string far = tmpFile("far.obj", "v 0 0 0\nv 1 0 0\nv 0 1e9 0\nf 1 2 3\n").string();
  try {
    loadMeshFile(far);
    ADD_FAILURE() << "a vertex 1e9 m out loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("meshes reach at most 20000 m"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(loadMeshFile(tmpFile("near.obj", "v 0 0 0\nv 1 0 0\nv 0 19999 0\nf 1 2 3\n").string()));
}

TEST(Mesh, UpAxisNamesParseAndOthersAreRefused) {
  MeshUp up = MeshUp::File;
  EXPECT_TRUE(parseMeshUp("-y", &up));
  EXPECT_EQ(up, MeshUp::NegY);
  EXPECT_TRUE(parseMeshUp("+z", &up));
  EXPECT_EQ(up, MeshUp::PosZ);
  EXPECT_STREQ(meshUpName(MeshUp::NegY), "-y");
  EXPECT_FALSE(parseMeshUp("Y_UP", &up));
  EXPECT_THROW(validateMeshFrame(MeshFrame{MeshUp::File, Eigen::Vector3d::Ones(), std::nan(""), 0}, "mesh[1]"),
               InputError);
}
