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
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "engine/errors.hpp"

namespace adit {
namespace {

// What the child sends: a status byte, then either an error text or the mesh.
enum : char { kMesh = 'M', kFailed = 'F' };

bool writeAll(int fd, const void* data, std::size_t n) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

bool readAll(int fd, void* data, std::size_t n) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    const ssize_t r = ::read(fd, p, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    n -= static_cast<std::size_t>(r);
  }
  return true;
}

// In the child: import with assimp and send the flattened, unscaled triangles.
void importAndSend(const std::string& path, int fd) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                                                     aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mNumMeshes == 0) {
    const std::string why = importer.GetErrorString();
    const char tag = kFailed;
    writeAll(fd, &tag, 1);
    writeAll(fd, why.data(), why.size());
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
  const std::uint64_t nv = v.size(), nt = t.size();
  if (writeAll(fd, &tag, 1) && writeAll(fd, &nv, sizeof nv) && writeAll(fd, &nt, sizeof nt) &&
      writeAll(fd, v.data(), nv * sizeof(double)))
    writeAll(fd, t.data(), nt * sizeof(std::int32_t));
}

// Reads path with assimp in a child process; InputError for a file it cannot read or that
// makes it crash.
TriangleMesh importIsolated(const std::string& path) {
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
  TriangleMesh out;
  std::string failure;
  bool whole = readAll(fds[0], &tag, 1);
  if (whole && tag == kMesh) {
    std::uint64_t nv = 0, nt = 0;
    whole = readAll(fds[0], &nv, sizeof nv) && readAll(fds[0], &nt, sizeof nt) && nv % 3 == 0 && nt % 3 == 0 &&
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
  return out;
}

std::atomic<int> g_imports{0};

struct Cached {
  std::uintmax_t size;
  std::int64_t mtime_ns;
  std::shared_ptr<const TriangleMesh> mesh;
};

}  // namespace

int meshImports() { return g_imports; }

TriangleMesh loadMeshFile(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw InputError("mesh file not found: " + path);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw InputError("mesh file not found: " + path);
  const std::string key = std::filesystem::weakly_canonical(path, ec).string();
  const std::int64_t mtime_ns = static_cast<std::int64_t>(st.st_mtim.tv_sec) * 1000000000 + st.st_mtim.tv_nsec;
  static std::mutex m;
  static std::map<std::string, Cached> cache;
  std::shared_ptr<const TriangleMesh> mesh;
  {
    std::lock_guard<std::mutex> lock(m);
    const auto it = cache.find(key);
    if (it != cache.end() && it->second.size == static_cast<std::uintmax_t>(st.st_size) &&
        it->second.mtime_ns == mtime_ns)
      mesh = it->second.mesh;
  }
  if (!mesh) {
    ++g_imports;
    auto fresh = std::make_shared<TriangleMesh>(importIsolated(path));
    if (fresh->triangles.empty()) throw InputError("mesh file " + path + " has no triangles");
    for (const auto& v : fresh->vertices)
      if (!v.allFinite()) throw InputError("mesh file " + path + " has non-finite vertices");
    mesh = fresh;
    std::lock_guard<std::mutex> lock(m);
    cache[key] = {static_cast<std::uintmax_t>(st.st_size), mtime_ns, mesh};
  }
  TriangleMesh out = *mesh;
  for (Eigen::Vector3d& v : out.vertices) v = v.cwiseProduct(scale);
  return out;
}

}  // namespace adit
