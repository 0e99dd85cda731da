#pragma once
// Meshes from files (OBJ, STL, PLY, glTF, Collada, FBX, 3DS, ... whatever assimp reads),
// flattened to one triangle mesh in adit's frame: x forward, y left, z up, metres.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "engine/triangle_mesh.hpp"

namespace adit {

// Which of the file's axes points up. File: what the file says. Collada (its up_axis) and
// 3DS come out of assimp +y up; glTF and X3D are +y up by their specs; FBX says it in
// GlobalSettings (UpAxis, UpAxisSign). Formats that carry nothing (OBJ, STL, PLY, OFF,
// 3MF) are taken as +z up, as CAD programs and scanners write them: say up = "y" for an
// OBJ exported with Blender's default settings.
enum class MeshUp { File, PosX, NegX, PosY, NegY, PosZ, NegZ };

// How a mesh file's coordinates become adit's: the up axis turned to +z (about x for y,
// about y for x), the file's unit made metres, then `scale` per axis, then `roll_deg` about
// x and `pitch_deg` about y. Heading (yaw) and position are the placement's.
struct MeshFrame {
  MeshUp up = MeshUp::File;
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  double roll_deg = 0.0, pitch_deg = 0.0;
};

// What a file says about itself, as `adit check` shows it.
struct MeshFileFacts {
  std::string format;            // assimp's importer ("Wavefront Object Importer")
  MeshUp up = MeshUp::PosZ;      // the file's up axis (never File)
  std::string up_from;           // why: "the file's metadata", "glTF's convention", ...
  double metres_per_unit = 1.0;  // FBX UnitScaleFactor / 100; Collada's unit assimp applies itself
  std::size_t triangles = 0;
};

// Throws InputError naming the file when it is missing, unreadable, has no triangles or
// makes the importer crash (it runs in a child process). Each file is parsed once per
// process (again only when its size or modification time changes), then placed per call.
TriangleMesh loadMeshFile(const std::string& path, const MeshFrame& frame = {});
MeshFileFacts meshFileFacts(const std::string& path);
// Parses the files not yet in the cache together, in one child process, which costs less
// than one by one (each import's first file faults in the importer's 32 MB of buffers). A
// file that is missing, unreadable or unusable is skipped: loadMeshFile reports it.
void preloadMeshFiles(const std::vector<std::string>& paths);
// How many files this process has parsed (for tests of the cache).
int meshImports();

// "x" (or "+x"), "-x", "y", "-y", "z", "-z", and "file" (MeshUp::File); false for anything
// else. meshUpName gives "+x", "-x", ...
bool parseMeshUp(const std::string& s, MeshUp* up);
const char* meshUpName(MeshUp up);
// Throws InputError naming key ("prop[2]", "tunnel") for a frame that cannot be placed:
// scales not positive or beyond TunnelLimits::kMaxMeshScale, angles not finite.
void validateMeshFrame(const MeshFrame& f, const std::string& key);

}  // namespace adit
