// Mesh files through assimp, read in a child process (a damaged file can make assimp crash
// or assert: that must end the import, not adit) and kept for the life of the process, so
// each file is parsed once however many times a scenario, a world and a renderer ask for it.
#include "engine/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/Importer.hpp>
#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "autonomy/geometry.hpp"
#include "engine/errors.hpp"
#include "engine/fd_io.hpp"
#include "engine/tunnel.hpp"

namespace adit {
namespace {

// What the child sends: a status byte, then either an error text or the mesh.
enum : char { kMesh = 'M', kFailed = 'F' };

// The child's writes: whole or not at all (fd_io's writeAll gives the errno; here only
// success matters, the parent sees a cut stream).
bool sendAll(int fd, const void* data, std::size_t n) { return writeAll(fd, data, n) == 0; }

// The importer's name and what the file says of its up axis and unit (see MeshUp).
struct FileFrame {
  std::int32_t up = static_cast<std::int32_t>(MeshUp::PosZ);
  double metres_per_unit = 1.0;
  std::string up_from = "no up axis in the format: adit's default, +z";
  std::string format;
};
FileFrame fileFrame(const aiScene& scene) {
  FileFrame f;
  aiString format;
  if (scene.mMetaData != nullptr && scene.mMetaData->Get("SourceAsset_Format", format)) f.format = format.C_Str();
  const auto says = [&f](const char* name) { return f.format.find(name) != std::string::npos; };
  if (says("Collada") || says("3DS")) {
    f.up = static_cast<std::int32_t>(MeshUp::PosY);
    f.up_from = "the file's up axis, which assimp turns to +y";
  } else if (says("glTF") || says("X3D")) {
    f.up = static_cast<std::int32_t>(MeshUp::PosY);
    f.up_from = "+y, by the format's specification";
  } else if (says("FBX")) {
    std::int32_t axis = 1, sign = 1;
    float cm_per_unit = 1.0f;  // FBX's default unit is the centimetre
    scene.mMetaData->Get("UpAxis", axis);
    scene.mMetaData->Get("UpAxisSign", sign);
    scene.mMetaData->Get("UnitScaleFactor", cm_per_unit);
    f.metres_per_unit = static_cast<double>(cm_per_unit) / 100.0;
    static constexpr MeshUp kPos[3] = {MeshUp::PosX, MeshUp::PosY, MeshUp::PosZ};
    static constexpr MeshUp kNeg[3] = {MeshUp::NegX, MeshUp::NegY, MeshUp::NegZ};
    if (axis >= 0 && axis <= 2) f.up = static_cast<std::int32_t>(sign < 0 ? kNeg[axis] : kPos[axis]);
    f.up_from = "the file's GlobalSettings (UpAxis, UnitScaleFactor)";
  }
  return f;
}

// In the child: import with assimp and send the file's frame and its flattened triangles.
void importAndSend(const std::string& path, int fd) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mNumMeshes == 0) {
    const std::string why = importer.GetErrorString();
    const char tag = kFailed;
    sendAll(fd, &tag, 1);
    sendAll(fd, why.data(), why.size());
    return;
  }
  std::vector<double> v;
  std::vector<std::int32_t> t;
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    const auto base = static_cast<std::int32_t>(v.size() / 3);
    for (unsigned i = 0; i < m->mNumVertices; ++i) {
      const aiVector3D& p = m->mVertices[i];
      v.insert(v.end(), {static_cast<double>(p.x), static_cast<double>(p.y), static_cast<double>(p.z)});
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      bool ok = true;
      for (int k = 0; k < 3; ++k) ok = ok && face.mIndices[k] < m->mNumVertices;
      if (!ok) continue;  // an index past the vertices: a cut or damaged file
      for (int k = 0; k < 3; ++k) t.push_back(base + static_cast<std::int32_t>(face.mIndices[k]));
    }
  }
  const char tag = kMesh;
  const FileFrame f = fileFrame(*scene);
  const std::uint32_t n_format = static_cast<std::uint32_t>(std::min<std::size_t>(f.format.size(), 256));
  const std::uint32_t n_from = static_cast<std::uint32_t>(f.up_from.size());
  const std::uint64_t nv = v.size(), nt = t.size();
  if (sendAll(fd, &tag, 1) && sendAll(fd, &f.up, sizeof f.up) &&
      sendAll(fd, &f.metres_per_unit, sizeof f.metres_per_unit) && sendAll(fd, &n_format, sizeof n_format) &&
      sendAll(fd, f.format.data(), n_format) && sendAll(fd, &n_from, sizeof n_from) &&
      sendAll(fd, f.up_from.data(), n_from) && sendAll(fd, &nv, sizeof nv) && sendAll(fd, &nt, sizeof nt) &&
      sendAll(fd, v.data(), nv * sizeof(double)))
    sendAll(fd, t.data(), nt * sizeof(std::int32_t));
}

// A parsed file as the child sent it: the triangles in the file's own axes and unit.
struct Parsed {
  TriangleMesh mesh;
  MeshFileFacts facts;
};

bool readString(int fd, std::string* s, std::uint32_t max) {
  std::uint32_t n = 0;
  if (!readAll(fd, &n, sizeof n) || n > max) return false;
  s->resize(n);
  return readAll(fd, s->data(), n);
}

// Reads path with assimp in a child process; InputError for a file it cannot read or that
// makes it crash.
Parsed importIsolated(const std::string& path) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throwIo("cannot read the mesh", path, errno);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throwIo("cannot read the mesh", path, err);
  }
  if (pid == 0) {
    ::close(fds[0]);
    // A fault is the importer's own end, told to the parent by the signal: no sanitizer's
    // handler reporting it, no assertion text on adit's stderr.
    for (const int sig : {SIGPIPE, SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, STDERR_FILENO);
    importAndSend(path, fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  char tag = 0;
  Parsed parsed;
  TriangleMesh& out = parsed.mesh;
  std::string failure;
  bool whole = readAll(fds[0], &tag, 1);
  if (whole && tag == kMesh) {
    std::int32_t up = 0;
    whole = readAll(fds[0], &up, sizeof up) && up > 0 && up <= static_cast<std::int32_t>(MeshUp::NegZ) &&
            readAll(fds[0], &parsed.facts.metres_per_unit, sizeof(double)) &&
            readString(fds[0], &parsed.facts.format, 256) && readString(fds[0], &parsed.facts.up_from, 256);
    parsed.facts.up = static_cast<MeshUp>(up);
    std::uint64_t nv = 0, nt = 0;
    whole = whole && readAll(fds[0], &nv, sizeof nv) && readAll(fds[0], &nt, sizeof nt) && nv % 3 == 0 && nt % 3 == 0 &&
            nv < (1ull << 34) && nt < (1ull << 34);
    std::vector<double> v(whole ? nv : 0);
    std::vector<std::int32_t> t(whole ? nt : 0);
    whole =
        whole && readAll(fds[0], v.data(), nv * sizeof(double)) && readAll(fds[0], t.data(), nt * sizeof(std::int32_t));
    for (std::size_t i = 0; whole && i < v.size(); i += 3) out.vertices.emplace_back(v[i], v[i + 1], v[i + 2]);
    for (std::size_t i = 0; whole && i < t.size(); i += 3) out.triangles.push_back({t[i], t[i + 1], t[i + 2]});
  } else if (whole && tag == kFailed) {
    char buf[4096];
    ssize_t n;
    while ((n = ::read(fds[0], buf, sizeof buf)) > 0) failure.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
  if (WIFSIGNALED(status))
    throw InputError("mesh file " + path + ": the importer (assimp) crashed reading it (signal " +
                     std::to_string(WTERMSIG(status)) + "): the file is damaged or cut short");
  if (tag == kFailed)
    throw InputError("mesh file " + path + " could not be read" + (failure.empty() ? "" : ": " + failure));
  if (!whole || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError("mesh file " + path + " could not be read (the importer stopped part way)");
  parsed.facts.triangles = out.triangles.size();
  return parsed;
}

// The rotation that turns the file's up axis to +z: about x for y, about y for x.
Eigen::Matrix3d upToZ(MeshUp up) {
  Eigen::Matrix3d r;
  switch (up) {
    case MeshUp::PosY: r << 1, 0, 0, 0, 0, -1, 0, 1, 0; break;  // (x, y, z) -> (x, -z, y)
    case MeshUp::NegY: r << 1, 0, 0, 0, 0, 1, 0, -1, 0; break;  // (x, y, z) -> (x, z, -y)
    case MeshUp::PosX: r << 0, 0, -1, 0, 1, 0, 1, 0, 0; break;  // (x, y, z) -> (-z, y, x)
    case MeshUp::NegX: r << 0, 0, 1, 0, 1, 0, -1, 0, 0; break;  // (x, y, z) -> (z, y, -x)
    case MeshUp::NegZ: r << 1, 0, 0, 0, -1, 0, 0, 0, -1; break;
    case MeshUp::PosZ:
    case MeshUp::File: r.setIdentity(); break;
  }
  return r;
}

std::atomic<int> g_imports{0};

struct Cached {
  std::uintmax_t size;
  std::int64_t mtime_ns;
  std::shared_ptr<const Parsed> parsed;
};

// The file as parsed, from this process's cache or the importer.
std::shared_ptr<const Parsed> parsedFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError("mesh file not found: " + path);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError("mesh file not found: " + path);
  const std::string key = std::filesystem::weakly_canonical(path, ec).string();
  const std::int64_t mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  static std::mutex m;
  static std::map<std::string, Cached> cache;
  {
    std::lock_guard<std::mutex> lock(m);
    const auto it = cache.find(key);
    if (it != cache.end() && it->second.size == static_cast<std::uintmax_t>(st.st_size) &&
        it->second.mtime_ns == mtime_ns)
      return it->second.parsed;
  }
  ++g_imports;
  auto fresh = std::make_shared<Parsed>(importIsolated(path));
  if (fresh->mesh.triangles.empty()) throw InputError("mesh file " + path + " has no triangles");
  for (const auto& v : fresh->mesh.vertices)
    if (!v.allFinite()) throw InputError("mesh file " + path + " has non-finite vertices");
  if (!(fresh->facts.metres_per_unit > 0) || !std::isfinite(fresh->facts.metres_per_unit))
    throw InputError("mesh file " + path + " gives a unit that is not a positive length");
  std::lock_guard<std::mutex> lock(m);
  cache[key] = {static_cast<std::uintmax_t>(st.st_size), mtime_ns, fresh};
  return fresh;
}

}  // namespace

int meshImports() { return g_imports; }

TriangleMesh loadMeshFile(const std::string& path, const MeshFrame& frame) {
  const std::shared_ptr<const Parsed> parsed = parsedFile(path);
  const MeshUp up = frame.up == MeshUp::File ? parsed->facts.up : frame.up;
  const Eigen::Matrix3d tilt = (Eigen::AngleAxisd(radians(frame.pitch_deg), Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(radians(frame.roll_deg), Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  const Eigen::Matrix3d to_z = upToZ(up) * parsed->facts.metres_per_unit;
  const bool plain =
      up == MeshUp::PosZ && parsed->facts.metres_per_unit == 1.0 && frame.roll_deg == 0.0 && frame.pitch_deg == 0.0;
  TriangleMesh out = parsed->mesh;
  for (Eigen::Vector3d& v : out.vertices)  // plain: exactly as before the frame existed
    v = plain ? Eigen::Vector3d(v.cwiseProduct(frame.scale))
              : Eigen::Vector3d(tilt * (to_z * v).cwiseProduct(frame.scale));
  double reach = 0.0;
  for (const Eigen::Vector3d& v : out.vertices) reach = std::max(reach, v.cwiseAbs().maxCoeff());
  if (reach > TunnelLimits::kMaxMeshReach_m) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  ": placed (unit %g m, scale up to %g), a vertex lies %.3g m from the mesh's origin; meshes reach at "
                  "most %g m (larger coordinates break double precision in contacts)",
                  parsed->facts.metres_per_unit, frame.scale.maxCoeff(), reach, TunnelLimits::kMaxMeshReach_m);
    throw InputError("mesh file " + path + buf);
  }
  return out;
}

MeshFileFacts meshFileFacts(const std::string& path) { return parsedFile(path)->facts; }

bool parseMeshUp(const std::string& s, MeshUp* up) {
  static const std::pair<const char*, MeshUp> kNames[] = {
      {"file", MeshUp::File}, {"x", MeshUp::PosX},  {"+x", MeshUp::PosX}, {"-x", MeshUp::NegX}, {"y", MeshUp::PosY},
      {"+y", MeshUp::PosY},   {"-y", MeshUp::NegY}, {"z", MeshUp::PosZ},  {"+z", MeshUp::PosZ}, {"-z", MeshUp::NegZ}};
  for (const auto& [name, value] : kNames)
    if (s == name) {
      *up = value;
      return true;
    }
  return false;
}

const char* meshUpName(MeshUp up) {
  switch (up) {
    case MeshUp::File: return "file";
    case MeshUp::PosX: return "+x";
    case MeshUp::NegX: return "-x";
    case MeshUp::PosY: return "+y";
    case MeshUp::NegY: return "-y";
    case MeshUp::PosZ: return "+z";
    case MeshUp::NegZ: return "-z";
  }
  return "?";
}

void validateMeshFrame(const MeshFrame& f, const std::string& key) {
  validateMeshScale(f.scale, key + ".scale");
  if (!std::isfinite(f.roll_deg)) throw InputError(key + ".roll: expected a finite angle in degrees");
  if (!std::isfinite(f.pitch_deg)) throw InputError(key + ".pitch: expected a finite angle in degrees");
}

}  // namespace adit
