#include "engine/renderer.hpp"
#include "autonomy/geometry.hpp"
#include "engine/mesh_simplify.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <stdexcept>

namespace adit {

namespace {
// One triangle mesh in GL buffers.
struct GpuGeometry {
  GLuint vbo = 0;        // lit pass: three vertices per triangle, each with the face normal
  GLuint positions = 0;  // labels pass: the mesh's own vertices, shared by its triangles,
  GLuint indices = 0;    // and their indices (the same triangles in the same order)
  bool smooth = false;   // a coarser copy: no vbo; positions carry vertex normals for the lit pass
  GLsizei vertices = 0;  // three per triangle
  double cell_m = 0;     // 0: the mesh as given; else a clustered copy with cubes this big
  Closure closure = Closure::Open;  // closed solids seen from outside draw only their near side
};

struct GpuMesh {
  std::vector<GpuGeometry> levels;  // [0] the mesh itself, then coarser copies (mesh_simplify)
  Eigen::Vector3d centre_M = Eigen::Vector3d::Zero();  // bounding sphere, model frame
  double radius = 0.0;
  Eigen::Vector3d lo_M = Eigen::Vector3d::Zero(), hi_M = Eigen::Vector3d::Zero();  // bounding box, model frame
  Eigen::Vector3f rgb;
  Label label;
  Eigen::Matrix4d T_WM = Eigen::Matrix4d::Identity();
  bool visible = true;
};
}  // namespace

// Per-pixel headlamp lighting: a light at the camera, falling off with distance, plus some
// ambient; both sides of a surface are lit (tunnel walls are seen from inside).
const char* const kVertexShader = R"(#version 120
varying vec3 n_eye;
varying vec3 p_eye;
void main() {
  p_eye = (gl_ModelViewMatrix * gl_Vertex).xyz;
  n_eye = gl_NormalMatrix * gl_Normal;
  gl_Position = ftransform();
})";
// The lit colour, shared by the fragment shaders below (each compiled after it).
const char* const kLampShader = R"(#version 120
varying vec3 n_eye;
varying vec3 p_eye;
uniform vec3 colour;
vec4 lampLit() {
  float d2 = dot(p_eye, p_eye);
  float lambert = abs(dot(n_eye, p_eye)) * inversesqrt(max(dot(n_eye, n_eye) * d2, 1e-24));
  float d = sqrt(d2);
  float lamp = min(1.0, lambert / (0.6 + 0.05 * d + 0.01 * d2));
  return vec4(min(colour * (0.18 + lamp), vec3(1.0)), 1.0);
}
)";
const char* const kFragmentShader = R"(
void main() { gl_FragColor = lampLit(); }
)";
// Both passes at once (Shade::Both): the lit colour into the first colour buffer, the labels
// into the second, as the fixed-function labels pass writes them (k / 255 stores k).
const char* const kPairFragmentShader = R"(
uniform vec3 label;
void main() {
  gl_FragData[0] = lampLit();
  gl_FragData[1] = vec4(label / 255.0, 1.0);
}
)";

// A shader from its source strings, in order.
GLuint compile(GLenum type, std::vector<const char*> src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, static_cast<GLsizei>(src.size()), src.data(), nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("renderer: shader does not compile: ") + log);
  }
  return s;
}

struct Fbo {
  GLuint fb = 0, colour = 0, depth = 0;
  GLuint labels = 0;  // a second colour buffer, for Shade::Both
};

// What a draw writes: the lit colour, the labels, or both at once into two colour buffers.
enum class Shade { Lit, Labels, Both };

GLuint link(const char* fragment_src) {
  const GLuint program = glCreateProgram();
  glAttachShader(program, compile(GL_VERTEX_SHADER, {kVertexShader}));
  glAttachShader(program, compile(GL_FRAGMENT_SHADER, {kLampShader, fragment_src}));
  glLinkProgram(program);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("renderer: shader program does not link");
  return program;
}

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  GLuint program = 0, pair_program = 0;
  GLint colour_loc = -1, pair_colour_loc = -1, pair_label_loc = -1;
  // OSMesa's own buffer stays 1 x 1: cameras render into a framebuffer object of their size,
  // kept for reuse. (Resizing OSMesa's buffer reallocates it, and OSMesa copies the whole of
  // it to user memory on every glFinish.)
  std::vector<std::uint8_t> window = std::vector<std::uint8_t>(4);
  std::map<std::tuple<int, int, bool>, Fbo> fbos;  // by width, height and a labels buffer
  std::vector<std::uint8_t> rgba_raw;
  std::vector<float> depth_raw;
  std::vector<GpuMesh> meshes;
  std::vector<std::pair<double, std::size_t>> order;  // (distance, mesh) of this frame's draws

  void makeCurrent() {
    if (OSMesaGetCurrentContext() == ctx) return;
    if (!OSMesaMakeCurrent(ctx, window.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("OSMesaMakeCurrent failed");
  }

  const Fbo& fbo(int w, int h, bool pair) {
    auto it = fbos.find({w, h, pair});
    if (it != fbos.end()) return it->second;
    Fbo f;
    glGenFramebuffers(1, &f.fb);
    glBindFramebuffer(GL_FRAMEBUFFER, f.fb);
    glGenRenderbuffers(1, &f.colour);
    glBindRenderbuffer(GL_RENDERBUFFER, f.colour);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, f.colour);
    if (pair) {
      glGenRenderbuffers(1, &f.labels);
      glBindRenderbuffer(GL_RENDERBUFFER, f.labels);
      glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
      glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER, f.labels);
    }
    glGenRenderbuffers(1, &f.depth);
    glBindRenderbuffer(GL_RENDERBUFFER, f.depth);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT24, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, f.depth);
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      throw std::runtime_error("renderer: incomplete framebuffer " + std::to_string(w) + "x" + std::to_string(h));
    return fbos.emplace(std::make_tuple(w, h, pair), f).first->second;
  }

  // The near-plane window of a frustum: left, right, bottom, top at distance near.
  struct Window {
    double l, r, b, t;
  };
  static Window whole(const CameraModel& cam) {
    const double tx = cam.near_m * std::tan(radians(0.5 * cam.hfov_deg));
    const double ty = cam.near_m * std::tan(radians(0.5 * cam.vfov_deg));
    return {-tx, tx, -ty, ty};
  }
  PixelRect begin(int w, int h, const PixelRect* only, bool pair = false);
  void sortVisible(const Eigen::Isometry3d& T_WC, double n, double sx, double sy);
  void draw(const Eigen::Isometry3d& T_WC, const CameraModel& cam, const Window& win, Shade shade,
            Detail detail = Detail::Exact);
  void readColour(const PixelRect& rect, RenderOutput& out);
  void readDepth(const PixelRect& rect, const CameraModel& cam, RenderOutput& out);
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {
  // llvmpipe rasterises on the calling thread: fastest here for small images, and a run
  // stays on one core (sweeps run one process per core). A user's setting wins.
  setenv("LP_NUM_THREADS", "0", 0);
  impl_->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
  if (impl_->ctx == nullptr) throw std::runtime_error("cannot create an OSMesa context");
  impl_->makeCurrent();
  impl_->program = link(kFragmentShader);
  impl_->colour_loc = glGetUniformLocation(impl_->program, "colour");
  impl_->pair_program = link(kPairFragmentShader);
  impl_->pair_colour_loc = glGetUniformLocation(impl_->pair_program, "colour");
  impl_->pair_label_loc = glGetUniformLocation(impl_->pair_program, "label");
}

Renderer::~Renderer() {
  if (impl_->ctx != nullptr) {
    impl_->makeCurrent();
    for (auto& m : impl_->meshes)
      for (auto& g : m.levels) {
        const GLuint buffers[3] = {g.vbo, g.positions, g.indices};
        glDeleteBuffers(3, buffers);
      }
    for (auto& [size, f] : impl_->fbos) {
      glDeleteFramebuffers(1, &f.fb);
      glDeleteRenderbuffers(1, &f.colour);
      glDeleteRenderbuffers(1, &f.depth);
      if (f.labels != 0) glDeleteRenderbuffers(1, &f.labels);
    }
    glDeleteProgram(impl_->program);
    glDeleteProgram(impl_->pair_program);
    OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
    OSMesaDestroyContext(impl_->ctx);
  }
}

namespace {
// Interleaved position and normal of each of the mesh's own vertices: the mean of its
// triangles' normals weighted by their areas.
std::vector<float> smoothVertices(const TriangleMesh& m) {
  std::vector<Eigen::Vector3d> normal(m.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]);
    for (int k = 0; k < 3; ++k) normal[t[k]] += n;
  }
  std::vector<float> data;
  data.reserve(m.vertices.size() * 6);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3d& p = m.vertices[i];
    const Eigen::Vector3d n = normal[i].norm() > 0 ? Eigen::Vector3d(normal[i].normalized()) : Eigen::Vector3d::UnitZ();
    data.insert(data.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                             static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
  }
  return data;
}

// The mesh as given (cell_m 0) keeps flat faces: three vertices per triangle for the lit
// pass. A coarser copy is drawn in both passes from its shared vertices with their normals:
// a third of the vertices to transform, and smooth shading hides where clusters merged.
GpuGeometry upload(const TriangleMesh& m, double cell_m) {
  GpuGeometry g;
  g.cell_m = cell_m;
  g.closure = closure(m);
  g.smooth = cell_m > 0;
  g.vertices = static_cast<GLsizei>(m.triangles.size() * 3);
  if (!g.smooth) {
    std::vector<float> data;
    data.reserve(m.triangles.size() * 18);
    for (const auto& t : m.triangles) {
      const Eigen::Vector3d n =
          (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& p = m.vertices[t[k]];
        data.insert(data.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                                 static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z())});
      }
    }
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size() * sizeof(float)), data.data(), GL_STATIC_DRAW);
  }
  // The labels pass needs no normals: each vertex is transformed once however many triangles
  // share it. The same float positions give the same pixels as the lit buffer's. (A coarser
  // copy's vertices carry their normals too: both its passes draw from this buffer.)
  std::vector<float> xyz;
  if (g.smooth) {
    xyz = smoothVertices(m);
  } else {
    xyz.reserve(m.vertices.size() * 3);
    for (const auto& p : m.vertices)
      xyz.insert(xyz.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())});
  }
  std::vector<GLuint> index;
  index.reserve(m.triangles.size() * 3);
  for (const auto& t : m.triangles)
    index.insert(index.end(), {static_cast<GLuint>(t[0]), static_cast<GLuint>(t[1]), static_cast<GLuint>(t[2])});
  glGenBuffers(1, &g.positions);
  glBindBuffer(GL_ARRAY_BUFFER, g.positions);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)), xyz.data(), GL_STATIC_DRAW);
  glGenBuffers(1, &g.indices);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indices);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(index.size() * sizeof(GLuint)), index.data(),
               GL_STATIC_DRAW);
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  return g;
}
}  // namespace

int Renderer::addMesh(const TriangleMesh& m, const Eigen::Vector3f& rgb, Label label) {
  impl_->makeCurrent();
  GpuMesh g;
  if (!m.vertices.empty()) {
    Eigen::Vector3d lo = m.vertices[0], hi = lo;
    for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
    g.centre_M = (lo + hi) / 2;
    g.radius = (hi - lo).norm() / 2;
    g.lo_M = lo;
    g.hi_M = hi;
  }
  g.rgb = rgb;
  g.label = label;
  g.levels.push_back(upload(m, 0.0));
  for (const MeshLevel& l : detailLevels(m)) g.levels.push_back(upload(l.mesh, l.cell_m));
  impl_->meshes.push_back(std::move(g));
  return static_cast<int>(impl_->meshes.size()) - 1;
}

Facing visibleFacing(Closure solid, double box_distance_m, double near_reach_m, bool window_flipped) {
  if (solid == Closure::Open || !(box_distance_m > near_reach_m)) return Facing::All;
  return (solid == Closure::Outward) != window_flipped ? Facing::Ccw : Facing::Cw;
}

void Renderer::setPose(int handle, const Eigen::Isometry3d& T_WM) { impl_->meshes.at(handle).T_WM = T_WM.matrix(); }
void Renderer::setVisible(int handle, bool visible) { impl_->meshes.at(handle).visible = visible; }

PixelRect Renderer::footprint(const Eigen::Isometry3d& T_WC, const CameraModel& cam, SemanticClass cls,
                              double max_depth_m) const {
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  const double fx = cam.fx(), fy = cam.fy(), cx = cam.cx(), cy = cam.cy();
  const PixelRect whole{0, 0, cam.width, cam.height};
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const GpuMesh& m : impl_->meshes) {
    if (!m.visible || m.label.cls != cls || m.levels[0].vertices == 0) continue;
    int behind = 0;
    double mu0 = 1e300, mu1 = -1e300, mv0 = 1e300, mv1 = -1e300, nearest = 1e300;
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d p_M((c & 1) ? m.hi_M.x() : m.lo_M.x(), (c & 2) ? m.hi_M.y() : m.lo_M.y(),
                                (c & 4) ? m.hi_M.z() : m.lo_M.z());
      const Eigen::Vector3d p = T_CW * (m.T_WM.topLeftCorner<3, 3>() * p_M + m.T_WM.topRightCorner<3, 1>());
      nearest = std::min(nearest, p.z());
      if (p.z() < cam.near_m) {
        ++behind;
        continue;
      }
      const double u = cx + fx * p.x() / p.z(), v = cy + fy * p.y() / p.z();
      mu0 = std::min(mu0, u), mu1 = std::max(mu1, u), mv0 = std::min(mv0, v), mv1 = std::max(mv1, v);
    }
    if (behind == 8) continue;     // wholly behind the near plane: never drawn
    if (nearest > max_depth_m) continue;  // wholly beyond the reader's depth
    if (behind > 0) return whole;  // straddles it: its projection is unbounded
    u0 = std::min(u0, mu0), u1 = std::max(u1, mu1), v0 = std::min(v0, mv0), v1 = std::max(v1, mv1);
  }
  if (u0 > u1) return {};
  PixelRect r;
  r.x0 = static_cast<int>(std::max(0.0, std::floor(u0) - 1));
  r.y0 = static_cast<int>(std::max(0.0, std::floor(v0) - 1));
  r.x1 = static_cast<int>(std::min<double>(cam.width, std::ceil(u1) + 1));
  r.y1 = static_cast<int>(std::min<double>(cam.height, std::ceil(v1) + 1));
  return r.empty() ? PixelRect{} : r;
}

// Binds a w x h framebuffer, clears it and limits drawing to `only` (when given); returns the
// rectangle that will be drawn.
PixelRect Renderer::Impl::begin(int w, int h, const PixelRect* only, bool pair) {
  makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, fbo(w, h, pair).fb);
  if (pair) {
    const GLenum both[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
    glDrawBuffers(2, both);
  }
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_DITHER);
  glClearColor(0.f, 0.f, 0.f, 1.f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  PixelRect rect{0, 0, w, h};
  if (only != nullptr) {
    rect = {std::max(0, only->x0), std::max(0, only->y0), std::min(w, only->x1), std::min(h, only->y1)};
    if (rect.empty()) rect = {0, 0, 0, 0};
    glEnable(GL_SCISSOR_TEST);  // GL rows run bottom-up
    glScissor(rect.x0, h - rect.y1, rect.x1 - rect.x0, rect.y1 - rect.y0);
  }
  return rect;
}

// This frame's meshes in `order`, nearest first: the visible ones whose bounding spheres
// reach into the frustum (near plane n, half-angle tangents sx, sy).
void Renderer::Impl::sortVisible(const Eigen::Isometry3d& T_WC, double n, double sx, double sy) {
  const Eigen::Isometry3d T_CW = T_WC.inverse();
  const double nx = 1.0 / std::sqrt(1 + sx * sx), ny = 1.0 / std::sqrt(1 + sy * sy);
  order.clear();
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    const GpuMesh& m = meshes[i];
    if (!m.visible) continue;
    const Eigen::Vector3d c = T_CW * (m.T_WM.topLeftCorner<3, 3>() * m.centre_M + m.T_WM.topRightCorner<3, 1>());
    const double r = m.radius;
    // Signed distances to the four side planes (inside positive) and the near plane.
    if (c.z() + r < n || (c.z() * sx - c.x()) * nx < -r || (c.z() * sx + c.x()) * nx < -r ||
        (c.z() * sy - c.y()) * ny < -r || (c.z() * sy + c.y()) * ny < -r)
      continue;
    order.emplace_back(std::max(0.0, c.norm() - r), i);
  }
  std::sort(order.begin(), order.end());
}

namespace {
// One mesh's triangles from its buffers, with normals for the lit pass.
void drawGeometry(const GpuGeometry& g, bool lit) {
  if (lit && !g.smooth) {
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glVertexPointer(3, GL_FLOAT, 6 * sizeof(float), nullptr);
    glNormalPointer(GL_FLOAT, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
    glDrawArrays(GL_TRIANGLES, 0, g.vertices);
    return;
  }
  const GLsizei stride = (g.smooth ? 6 : 3) * sizeof(float);
  glBindBuffer(GL_ARRAY_BUFFER, g.positions);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.indices);
  glVertexPointer(3, GL_FLOAT, stride, nullptr);
  if (lit) glNormalPointer(GL_FLOAT, stride, reinterpret_cast<const void*>(3 * sizeof(float)));
  glDrawElements(GL_TRIANGLES, g.vertices, GL_UNSIGNED_INT, nullptr);
}
}  // namespace

// Culls meshes outside the frustum and draws the rest front to back, so the depth test
// rejects hidden fragments early (llvmpipe's cost is mostly fill).
void Renderer::Impl::draw(const Eigen::Isometry3d& T_WC, const CameraModel& cam, const Window& win, Shade shade,
                          Detail detail) {
  const bool lit = shade != Shade::Labels;
  const double n = cam.near_m, f = cam.far_m;
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glFrustum(win.l, win.r, win.b, win.t, n, f);

  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  glDisable(GL_LIGHTING);
  glShadeModel(GL_FLAT);
  // Labels alone: fixed function, exact flat colours.
  glUseProgram(shade == Shade::Lit ? program : shade == Shade::Both ? pair_program : 0);
  // GL eye frame from the optical frame: y and z flip.
  Eigen::Matrix4d gl_from_optical = Eigen::Matrix4d::Identity();
  gl_from_optical(1, 1) = -1;
  gl_from_optical(2, 2) = -1;
  const Eigen::Matrix4d view = gl_from_optical * T_WC.inverse().matrix();

  const double sx = std::tan(radians(0.5 * cam.hfov_deg)), sy = std::tan(radians(0.5 * cam.vfov_deg));
  sortVisible(T_WC, n, sx, sy);
  glEnableClientState(GL_VERTEX_ARRAY);
  if (lit) glEnableClientState(GL_NORMAL_ARRAY);
  // Screen detail: the coarsest copy whose cubes, at the nearest point of the mesh's box,
  // are at most kScreenCellPixels wide in this camera, and of a closed solid seen from
  // outside only the triangles that face the camera (visibleFacing).
  const double px_per_m = std::max(cam.fx(), cam.fy());
  const double near_reach_m = n * std::sqrt(1 + sx * sx + sy * sy);
  const bool flipped = win.b > win.t;  // rows run top-down: the window's winding is mirrored
  for (const auto& [dist, index] : order) {
    const GpuMesh& mesh = meshes[index];
    const GpuGeometry* m = &mesh.levels[0];
    Facing facing = Facing::All;
    if (detail == Detail::Screen) {
      const Eigen::Matrix3d R_WM = mesh.T_WM.topLeftCorner<3, 3>();
      const Eigen::Vector3d p_M = R_WM.inverse() * (T_WC.translation() - mesh.T_WM.topRightCorner<3, 1>());
      const double box_m = (p_M - p_M.cwiseMax(mesh.lo_M).cwiseMin(mesh.hi_M)).norm();
      for (const GpuGeometry& g : mesh.levels)
        if (g.cell_m * px_per_m <= kScreenCellPixels * std::max(box_m, n)) m = &g;
      facing = visibleFacing(mesh.levels[0].closure, box_m, near_reach_m, flipped);
    }
    if (facing == Facing::All) {
      glDisable(GL_CULL_FACE);
    } else {
      glEnable(GL_CULL_FACE);  // culls the back: the winding glFrontFace does not name
      glFrontFace(facing == Facing::Ccw ? GL_CCW : GL_CW);
    }
    const Eigen::Matrix4d mv = view * mesh.T_WM;
    glLoadMatrixd(mv.data());
    if (shade == Shade::Lit) {
      glUniform3f(colour_loc, mesh.rgb.x(), mesh.rgb.y(), mesh.rgb.z());
    } else if (shade == Shade::Both) {
      glUniform3f(pair_colour_loc, mesh.rgb.x(), mesh.rgb.y(), mesh.rgb.z());
      glUniform3f(pair_label_loc, static_cast<GLfloat>(mesh.label.cls), mesh.label.material, mesh.label.instance);
    } else {
      glColor3ub(static_cast<GLubyte>(mesh.label.cls), mesh.label.material, mesh.label.instance);
    }
    drawGeometry(*m, lit);
  }
  glBindBuffer(GL_ARRAY_BUFFER, 0);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, 0);
  glDisableClientState(GL_VERTEX_ARRAY);
  glDisableClientState(GL_NORMAL_ARRAY);
  glUseProgram(0);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_CULL_FACE);
  glFrontFace(GL_CCW);
}

// Reads back the drawn rectangle (GL rows run bottom-up) and flips it to top-down; outside
// it, background.
void Renderer::Impl::readColour(const PixelRect& rect, RenderOutput& out) {
  const int w = out.width, h = out.height;
  const int rw = rect.x1 - rect.x0, rh = rect.y1 - rect.y0;
  if (rw < w || rh < h) {
    std::uint8_t* p = out.rgba.data();
    const std::size_t len = out.rgba.size();
    for (std::size_t i = 0; i < len; i += 4) p[i] = 0, p[i + 1] = 0, p[i + 2] = 0, p[i + 3] = 255;
  }
  rgba_raw.resize(static_cast<std::size_t>(rw) * rh * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  if (rw > 0 && rh > 0) glReadPixels(rect.x0, h - rect.y1, rw, rh, GL_RGBA, GL_UNSIGNED_BYTE, rgba_raw.data());
  const std::size_t row = static_cast<std::size_t>(rw) * 4;
  for (int j = 0; j < rh; ++j)
    std::copy_n(&rgba_raw[j * row], row, &out.rgba[(static_cast<std::size_t>(rect.y1 - 1 - j) * w + rect.x0) * 4]);
}

// Reads back the depth of the drawn rectangle as metres along the optical axis; outside it
// and where nothing was drawn, infinity.
void Renderer::Impl::readDepth(const PixelRect& rect, const CameraModel& cam, RenderOutput& out) {
  const int w = out.width, h = out.height;
  const int rw = rect.x1 - rect.x0, rh = rect.y1 - rect.y0;
  const float inf = std::numeric_limits<float>::infinity();
  out.depth_m.resize(static_cast<std::size_t>(w) * h);
  if (rw < w || rh < h) std::fill(out.depth_m.begin(), out.depth_m.end(), inf);
  depth_raw.resize(static_cast<std::size_t>(rw) * rh);
  if (rw > 0 && rh > 0) glReadPixels(rect.x0, h - rect.y1, rw, rh, GL_DEPTH_COMPONENT, GL_FLOAT, depth_raw.data());
  // Window depth d in [0, 1] to z: n f / (f - (f - n) d), in float (the buffer has 24 bits).
  const double n = cam.near_m, f = cam.far_m;
  const float nf = static_cast<float>(n * f), ff = static_cast<float>(f), fn = static_cast<float>(f - n);
  for (int j = 0; j < rh; ++j) {
    const float* src = &depth_raw[static_cast<std::size_t>(j) * rw];
    float* dst = &out.depth_m[static_cast<std::size_t>(rect.y1 - 1 - j) * w + rect.x0];
    for (int x = 0; x < rw; ++x) {
      const float d = src[x];
      dst[x] = d >= 1.0f ? inf : nf / (ff - fn * d);
    }
  }
}

void Renderer::render(const Eigen::Isometry3d& T_WC, const CameraModel& cam, Pass pass, RenderOutput& out,
                      bool want_depth, const PixelRect* only) {
  out.width = cam.width;
  out.height = cam.height;
  out.rgba.resize(static_cast<std::size_t>(cam.width) * cam.height * 4);
  const PixelRect rect = impl_->begin(cam.width, cam.height, only);
  impl_->draw(T_WC, cam, Impl::whole(cam), pass == Pass::Lit ? Shade::Lit : Shade::Labels);
  impl_->readColour(rect, out);
  if (want_depth)
    impl_->readDepth(rect, cam, out);
  else
    out.depth_m.clear();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::renderRgb(const Eigen::Isometry3d& T_WC, const CameraModel& cam, Pass pass, std::uint8_t* rgb24,
                         std::size_t row_bytes, Detail detail) {
  impl_->begin(cam.width, cam.height, nullptr);
  Impl::Window win = Impl::whole(cam);
  std::swap(win.b, win.t);  // GL row 0 is the image's top row
  impl_->draw(T_WC, cam, win, pass == Pass::Lit ? Shade::Lit : Shade::Labels, detail);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, static_cast<GLint>(row_bytes / 3));
  glReadPixels(0, 0, cam.width, cam.height, GL_RGB, GL_UNSIGNED_BYTE, rgb24);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::renderRgbPair(const Eigen::Isometry3d& T_WC, const CameraModel& cam, std::uint8_t* lit_rgb24,
                             std::uint8_t* labels_rgb24, std::size_t row_bytes, Detail detail) {
  impl_->begin(cam.width, cam.height, nullptr, true);
  Impl::Window win = Impl::whole(cam);
  std::swap(win.b, win.t);  // GL row 0 is the image's top row
  impl_->draw(T_WC, cam, win, Shade::Both, detail);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glPixelStorei(GL_PACK_ROW_LENGTH, static_cast<GLint>(row_bytes / 3));
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glReadPixels(0, 0, cam.width, cam.height, GL_RGB, GL_UNSIGNED_BYTE, lit_rgb24);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glReadPixels(0, 0, cam.width, cam.height, GL_RGB, GL_UNSIGNED_BYTE, labels_rgb24);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ROW_LENGTH, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::renderGrid(const Eigen::Isometry3d& T_WC, const CameraModel& cam, int stride, int ox, int oy, Pass pass,
                          RenderOutput& out) {
  const int w = (cam.width - ox + stride - 1) / stride, h = (cam.height - oy + stride - 1) / stride;
  // Pixel u of the whole image has its centre at l + (u + 0.5) (r - l) / width on the near
  // plane; the small image's pixel i must have its centre at that of u = ox + stride i, so
  // its window starts (ox + 0.5 - stride / 2) whole pixels in and is w * stride of them wide.
  // Rows likewise, from the top.
  const Impl::Window all = Impl::whole(cam);
  const double px = (all.r - all.l) / cam.width, py = (all.t - all.b) / cam.height;
  Impl::Window win;
  win.l = all.l + (ox + 0.5 - 0.5 * stride) * px;
  win.r = win.l + w * stride * px;
  win.t = all.t - (oy + 0.5 - 0.5 * stride) * py;
  win.b = win.t - h * stride * py;
  out.width = w;
  out.height = h;
  out.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  const PixelRect rect = impl_->begin(w, h, nullptr);
  impl_->draw(T_WC, cam, win, pass == Pass::Lit ? Shade::Lit : Shade::Labels);
  impl_->readColour(rect, out);
  impl_->readDepth(rect, cam, out);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace adit
