#pragma once
// Off-screen OpenGL through OSMesa (no display, no GPU). One context per renderer; any
// number of cameras render from it. Two passes: lit colour, and labels (flat colours that
// encode semantic class, material and instance per pixel). Both give the depth buffer.
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "engine/camera_model.hpp"
#include "engine/materials.hpp"
#include "engine/mesh_simplify.hpp"
#include "engine/triangle_mesh.hpp"

namespace adit {

struct Label {
  SemanticClass cls = SemanticClass::None;
  std::uint8_t material = 0;
  std::uint8_t instance = 0;
};

struct RenderOutput {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;  // top row first; labels pass: r = class, g = material, b = instance
  std::vector<float> depth_m;      // z-depth along the optical axis; +inf where nothing was hit
  Label labelAt(int x, int y) const {
    const std::uint8_t* p = &rgba[4 * (static_cast<std::size_t>(y) * width + x)];
    return {static_cast<SemanticClass>(p[0]), p[1], p[2]};
  }
};

// Pixels [x0, x1) x [y0, y1) of an image, top row 0.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool empty() const { return x1 <= x0 || y1 <= y0; }
};

// Exact: every mesh as given (sensors). Screen: a large mesh (mesh_simplify's detailLevels)
// may be drawn from a coarser copy whose merged vertices, where the mesh comes nearest the
// camera, span at most kScreenCellPixels pixels (pictures for people: the video).
enum class Detail { Exact, Screen };
inline constexpr double kScreenCellPixels = 8.0;

// Which of a mesh's triangles Screen detail draws: all of them, or only those wound
// counter-clockwise (Ccw) or clockwise (Cw) in the window. A closed solid (mesh_simplify's
// closure) whose bounding box is farther from the camera than the near plane's corners
// (near_reach_m) shows only the triangles that face the camera, which every ray from outside
// meets first; its coarser copies are drawn the same way. The outward side of an Outward
// solid is counter-clockwise unless the window's rows are flipped (renderRgb's are).
enum class Facing { All, Ccw, Cw };
Facing visibleFacing(Closure solid, double box_distance_m, double near_reach_m, bool window_flipped);

class Renderer {
 public:
  enum class Pass { Lit, Labels };
  Renderer();  // throws std::runtime_error if no OSMesa context can be made
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Adds a mesh in its model frame; returns its handle. Pose defaults to identity.
  int addMesh(const TriangleMesh& m, const Eigen::Vector3f& rgb, Label label);
  void setPose(int handle, const Eigen::Isometry3d& T_WM);
  void setVisible(int handle, bool visible);
  // want_depth = false skips reading back the depth buffer (out.depth_m is left empty).
  // With `only`, just the pixels inside it are drawn (each exactly as in a whole image); the
  // rest of out is background (label None, depth +inf).
  void render(const Eigen::Isometry3d& T_WC, const CameraModel& cam, Pass pass, RenderOutput& out,
              bool want_depth = true, const PixelRect* only = nullptr);
  // Colour only, written as RGB24 straight into an image: pixel (x, y) of the camera at
  // rgb24 + y * row_bytes + 3 x, top row first (labels pass: r = class, g = material, b =
  // instance); row_bytes a multiple of 3. For video panels: no depth, no intermediate copy.
  // The image is drawn upside down so that GL's bottom-up rows read out top-down; a pixel on
  // a triangle edge may differ from render()'s by the rasteriser's fill rule.
  void renderRgb(const Eigen::Isometry3d& T_WC, const CameraModel& cam, Pass pass, std::uint8_t* rgb24,
                 std::size_t row_bytes, Detail detail);
  // Both passes of one view in one draw (each mesh transformed and rasterised once, two
  // colour buffers written): the same bytes as renderRgb's Lit into lit_rgb24 and Labels into
  // labels_rgb24, both images row_bytes a row.
  void renderRgbPair(const Eigen::Isometry3d& T_WC, const CameraModel& cam, std::uint8_t* lit_rgb24,
                     std::uint8_t* labels_rgb24, std::size_t row_bytes, Detail detail);
  // Only the pixels (ox + stride i, oy + stride j) of the camera's image, each exactly where it
  // is in the whole image (the frustum is cut so that this small image's pixel centres fall on
  // them): out is (width - ox + stride - 1) / stride wide, likewise high, labels and depth.
  // Rendering a depth camera's frame for a reader of one pixel in stride x stride costs about
  // that fraction of a whole one.
  void renderGrid(const Eigen::Isometry3d& T_WC, const CameraModel& cam, int stride, int ox, int oy, Pass pass,
                  RenderOutput& out);
  // The pixels where visible meshes of class cls can appear in this camera (the projections
  // of their bounding boxes, a pixel wider; the whole image when one reaches behind the
  // camera); empty when none is in view. Occlusion is not considered.
  // Meshes wholly deeper than max_depth_m (every corner of their box: z-depth along the
  // optical axis) are left out, for a reader that ignores what lies beyond that depth.
  PixelRect footprint(const Eigen::Isometry3d& T_WC, const CameraModel& cam, SemanticClass cls,
                      double max_depth_m = std::numeric_limits<double>::infinity()) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit
