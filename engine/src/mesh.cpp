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
constexpr std::uint32_t kMaxFailure = 4096;  // bytes of the importer's error text passed on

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
    const std::string why = std::string(importer.GetErrorString()).substr(0, kMaxFailure);
    const char tag = kFailed;
    const auto n = static_cast<std::uint32_t>(why.size());
    if (sendAll(fd, &tag, 1) && sendAll(fd, &n, sizeof n)) sendAll(fd, why.data(), n);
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

// One file's import as the child sent it: its mesh, the importer's error, or nothing whole
// (the child stopped before it: a crash, or a cut stream).
struct Imported {
  enum Status { Mesh, Failed, Cut } status = Cut;
  Parsed parsed;
  std::string failure;
};

// Reads one file's result from the child.
Imported readImported(int fd) {
  Imported r;
  char tag = 0;
  if (!readAll(fd, &tag, 1)) return r;
  if (tag == kFailed) {
    if (readString(fd, &r.failure, kMaxFailure)) r.status = Imported::Failed;
    return r;
  }
  if (tag != kMesh) return r;
  Parsed& parsed = r.parsed;
  std::int32_t up = 0;
  bool whole = readAll(fd, &up, sizeof up) && up > 0 && up <= static_cast<std::int32_t>(MeshUp::NegZ) &&
               readAll(fd, &parsed.facts.metres_per_unit, sizeof(double)) &&
               readString(fd, &parsed.facts.format, 256) && readString(fd, &parsed.facts.up_from, 256);
  parsed.facts.up = static_cast<MeshUp>(up);
  std::uint64_t nv = 0, nt = 0;
  whole = whole && readAll(fd, &nv, sizeof nv) && readAll(fd, &nt, sizeof nt) && nv % 3 == 0 && nt % 3 == 0 &&
          nv < (1ull << 34) && nt < (1ull << 34);
  std::vector<double> v(whole ? nv : 0);
  std::vector<std::int32_t> t(whole ? nt : 0);
  whole = whole && readAll(fd, v.data(), nv * sizeof(double)) && readAll(fd, t.data(), nt * sizeof(std::int32_t));
  if (!whole) return r;
  TriangleMesh& out = parsed.mesh;
  for (std::size_t i = 0; i < v.size(); i += 3) out.vertices.emplace_back(v[i], v[i + 1], v[i + 2]);
  for (std::size_t i = 0; i < t.size(); i += 3) out.triangles.push_back({t[i], t[i + 1], t[i + 2]});
  parsed.facts.triangles = out.triangles.size();
  r.status = Imported::Mesh;
  return r;
}

// Reads the files with assimp, one after the other in one child process (the importer's
// first file costs the most: it faults in its buffers, which the next files reuse). Returns
// a result per file; *status is the child's wait status.
std::vector<Imported> importIsolated(const std::vector<std::string>& paths, int* status) {
  const std::string& first = paths.front();
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throwIo("cannot read the mesh", first, errno);
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throwIo("cannot read the mesh", first, err);
  }
  if (pid == 0) {
    ::close(fds[0]);
    // A fault is the importer's own end, told to the parent by the signal: no sanitizer's
    // handler reporting it, no assertion text on adit's stderr.
    for (const int sig : {SIGPIPE, SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) std::signal(sig, SIG_DFL);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, STDERR_FILENO);
    for (const std::string& path : paths) importAndSend(path, fds[1]);
    ::_exit(0);
  }
  ::close(fds[1]);
  std::vector<Imported> out(paths.size());
  for (Imported& r : out) {
    r = readImported(fds[0]);
    if (r.status == Imported::Cut) break;  // the rest stay Cut
  }
  ::close(fds[0]);
  *status = 0;
  while (::waitpid(pid, status, 0) < 0 && errno == EINTR) {}
  return out;
}

// Reads path with assimp in a child process; InputError for a file it cannot read or that
// makes it crash.
Parsed importIsolated(const std::string& path) {
  int status = 0;
  Imported r = std::move(importIsolated(std::vector<std::string>{path}, &status).front());
  if (WIFSIGNALED(status))
    throw InputError("mesh file " + path + ": the importer (assimp) crashed reading it (signal " +
                     std::to_string(WTERMSIG(status)) + "): the file is damaged or cut short");
  if (r.status == Imported::Failed)
    throw InputError("mesh file " + path + " could not be read" + (r.failure.empty() ? "" : ": " + r.failure));
  if (r.status != Imported::Mesh || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw InputError("mesh file " + path + " could not be read (the importer stopped part way)");
  return std::move(r.parsed);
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

// A file as the cache knows it: a file whose size or modification time changed is parsed
// again.
struct FileId {
  std::string key;  // the canonical path
  std::uintmax_t size = 0;
  std::int64_t mtime_ns = 0;
};
bool fileId(const std::string& path, FileId* id) {
  std::error_code ec;
  struct stat st {};
  if (!std::filesystem::is_regular_file(path, ec) || ::stat(path.c_str(), &st) != 0) return false;
  id->key = std::filesystem::weakly_canonical(path, ec).string();
  id->size = static_cast<std::uintmax_t>(st.st_size);
  id->mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  return true;
}

// The process's parsed files (a function's static: built on first use, whatever order the
// translation units start in).
struct Cache {
  std::mutex m;
  std::map<std::string, Cached> files;
};
Cache& cache() {
  static Cache c;
  return c;
}

std::shared_ptr<const Parsed> cached(const FileId& id) {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.m);
  const auto it = c.files.find(id.key);
  if (it != c.files.end() && it->second.size == id.size && it->second.mtime_ns == id.mtime_ns) return it->second.parsed;
  return nullptr;
}

void store(const FileId& id, std::shared_ptr<const Parsed> parsed) {
  Cache& c = cache();
  std::lock_guard<std::mutex> lock(c.m);
  c.files[id.key] = {id.size, id.mtime_ns, std::move(parsed)};
}

// Why a parsed file cannot be used (" has no triangles"), or "".
std::string unusable(const Parsed& p) {
  if (p.mesh.triangles.empty()) return " has no triangles";
  for (const auto& v : p.mesh.vertices)
    if (!v.allFinite()) return " has non-finite vertices";
  if (!(p.facts.metres_per_unit > 0) || !std::isfinite(p.facts.metres_per_unit))
    return " gives a unit that is not a positive length";
  return "";
}

// The file as parsed, from this process's cache or the importer.
std::shared_ptr<const Parsed> parsedFile(const std::string& path) {
  FileId id;
  if (!fileId(path, &id)) throw InputError("mesh file not found: " + path);
  if (auto hit = cached(id)) return hit;
  ++g_imports;
  auto fresh = std::make_shared<Parsed>(importIsolated(path));
  const std::string why = unusable(*fresh);
  if (!why.empty()) throw InputError("mesh file " + path + why);
  store(id, fresh);
  return fresh;
}

}  // namespace

int meshImports() { return g_imports; }

void preloadMeshFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> todo;
  std::vector<FileId> ids;
  for (const std::string& path : paths) {
    FileId id;
    if (path.empty() || !fileId(path, &id) || cached(id)) continue;
    if (std::any_of(ids.begin(), ids.end(), [&](const FileId& o) { return o.key == id.key; })) continue;
    todo.push_back(path);
    ids.push_back(std::move(id));
  }
  if (todo.size() < 2) return;  // one file: loadMeshFile's own import is the same work
  g_imports += static_cast<int>(todo.size());
  int status = 0;
  std::vector<Imported> got = importIsolated(todo, &status);
  for (std::size_t i = 0; i < got.size(); ++i)
    if (got[i].status == Imported::Mesh && unusable(got[i].parsed).empty())
      store(ids[i], std::make_shared<Parsed>(std::move(got[i].parsed)));
}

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
