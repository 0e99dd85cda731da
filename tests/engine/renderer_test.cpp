#include "engine/renderer.hpp"

#include <gtest/gtest.h>
#include <algorithm>
#include <limits>

#include <cmath>
#include <cstring>

#include "engine/sensors_def.hpp"

using namespace adit;

namespace {
// A camera at the origin looking along world +x (as a body at rest looks forward).
Eigen::Isometry3d lookingForward() { return forwardCamera(Eigen::Vector3d::Zero(), 0.0); }
}  // namespace

TEST(Renderer, WallAtKnownDistanceGivesThatDepthEverywhere) {
  Renderer r;
  r.addMesh(boxMesh(Eigen::Vector3d(0.2, 100, 100), Eigen::Vector3d(3.1, 0, 0)), {1, 1, 1},
            {SemanticClass::Wall, 0, 0});
  RenderOutput out;
  CameraModel cam;
  r.render(lookingForward(), cam, Renderer::Pass::Labels, out);
  for (float z : out.depth_m) ASSERT_NEAR(z, 3.0, 1e-3);
  EXPECT_EQ(out.labelAt(10, 10).cls, SemanticClass::Wall);
}

TEST(Renderer, FieldOfViewMatchesTheIntrinsics) {
  // A thin pole 20 deg to the left and a thin bar 15 deg up must land where fx, fy say.
  Renderer r;
  const double d = 5.0;
  r.addMesh(boxMesh(Eigen::Vector3d(0.02, 0.02, 100), Eigen::Vector3d(d, d * std::tan(20 * M_PI / 180), 0)), {1, 1, 1},
            {SemanticClass::Prop, 0, 1});
  r.addMesh(boxMesh(Eigen::Vector3d(0.02, 100, 0.02), Eigen::Vector3d(d, 0, d * std::tan(15 * M_PI / 180))), {1, 1, 1},
            {SemanticClass::Prop, 0, 2});
  CameraModel cam;
  cam.width = 640;
  cam.height = 480;
  RenderOutput out;
  r.render(lookingForward(), cam, Renderer::Pass::Labels, out);
  double sum_u = 0, sum_v = 0;
  int nu = 0, nv = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const Label l = out.labelAt(x, y);
      if (l.cls != SemanticClass::Prop) continue;
      if (l.instance == 1 && y == cam.height - 1) sum_u += x + 0.5, ++nu;
      if (l.instance == 2 && x == 0) sum_v += y + 0.5, ++nv;
    }
  ASSERT_GT(nu, 0);
  ASSERT_GT(nv, 0);
  EXPECT_NEAR(sum_u / nu, cam.cx() - cam.fx() * std::tan(20 * M_PI / 180), 1.0);
  EXPECT_NEAR(sum_v / nv, cam.cy() - cam.fy() * std::tan(15 * M_PI / 180), 1.0);
  // The image edges are at half the field of view.
  EXPECT_NEAR(cam.fx(), 320 / std::tan(35 * M_PI / 180), 1e-9);
}

TEST(Renderer, NothingInViewIsInfinitelyFar) {
  Renderer r;
  RenderOutput out;
  r.render(lookingForward(), CameraModel{}, Renderer::Pass::Lit, out);
  for (float z : out.depth_m) ASSERT_TRUE(std::isinf(z));
}

TEST(Renderer, CamerasOfDifferentSizesShareOneContext) {
  Renderer r;
  r.addMesh(boxMesh(Eigen::Vector3d(0.2, 100, 100), Eigen::Vector3d(2.1, 0, 0)), {1, 0, 0},
            {SemanticClass::Wall, 0, 0});
  RenderOutput a, b;
  CameraModel small, large;
  large.width = 800;
  large.height = 600;
  r.render(lookingForward(), small, Renderer::Pass::Lit, a);
  r.render(lookingForward(), large, Renderer::Pass::Lit, b);
  r.render(lookingForward(), small, Renderer::Pass::Lit, b);
  EXPECT_EQ(a.rgba, b.rgba);
  const std::size_t centre = 4 * (static_cast<std::size_t>(small.height / 2) * small.width + small.width / 2);
  EXPECT_GT(a.rgba[centre], 150);  // the headlamp lights the red wall ahead
  EXPECT_LT(a.rgba[centre + 1], 60);
}

namespace {
// A wall 6 m ahead, a floor, and a person-sized box 4 m ahead, a little to the left.
Renderer& personScene(Renderer& r) {
  r.addMesh(boxMesh(Eigen::Vector3d(0.2, 20, 10), Eigen::Vector3d(6.1, 0, 0)), {1, 1, 1}, {SemanticClass::Wall, 1, 0});
  r.addMesh(boxMesh(Eigen::Vector3d(20, 20, 0.1), Eigen::Vector3d(0, 0, -0.6)), {1, 1, 1},
            {SemanticClass::Floor, 2, 0});
  r.addMesh(boxMesh(Eigen::Vector3d(0.3, 0.5, 1.75), Eigen::Vector3d(4, 0.6, 0.3)), {1, 1, 1},
            {SemanticClass::Person, 3, 1});
  return r;
}
}  // namespace

TEST(Renderer, FootprintHoldsEveryPixelOfTheClassAndLittleElse) {
  Renderer r;
  personScene(r);
  CameraModel cam;
  RenderOutput out;
  r.render(lookingForward(), cam, Renderer::Pass::Labels, out);
  const PixelRect f = r.footprint(lookingForward(), cam, SemanticClass::Person);
  ASSERT_FALSE(f.empty());
  int inside = 0, outside = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      if (out.labelAt(x, y).cls == SemanticClass::Person)
        (x >= f.x0 && x < f.x1 && y >= f.y0 && y < f.y1 ? inside : outside)++;
  EXPECT_GT(inside, 500);
  EXPECT_EQ(outside, 0);
  // Tight: the box is a box, so its projection nearly fills the rectangle.
  EXPECT_GT(inside, 0.6 * (f.x1 - f.x0) * (f.y1 - f.y0));
  // Nobody of that class in view (turned away), or no such class at all: empty.
  const Eigen::Isometry3d back =
      Eigen::Isometry3d(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ())) * lookingForward();
  EXPECT_TRUE(r.footprint(back, cam, SemanticClass::Person).empty());
  EXPECT_TRUE(r.footprint(lookingForward(), cam, SemanticClass::Forklift).empty());
  // A reader blind beyond some depth: a person wholly deeper is left out, one reaching
  // nearer is kept (its nearest pixel is no nearer than its box's nearest corner).
  float nearest = std::numeric_limits<float>::infinity();
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x)
      if (out.labelAt(x, y).cls == SemanticClass::Person)
        nearest = std::min(nearest, out.depth_m[static_cast<std::size_t>(y) * cam.width + x]);
  ASSERT_TRUE(std::isfinite(nearest));
  EXPECT_FALSE(r.footprint(lookingForward(), cam, SemanticClass::Person, nearest + 0.01).empty());
  EXPECT_TRUE(r.footprint(lookingForward(), cam, SemanticClass::Person, nearest - 1.0).empty());  // a box < 1 m deep
}

TEST(Renderer, APartialRenderIsTheWholeImageInsideAndBackgroundOutside) {
  Renderer r;
  personScene(r);
  CameraModel cam;
  cam.width = 424;
  RenderOutput whole, part;
  r.render(lookingForward(), cam, Renderer::Pass::Labels, whole);
  const PixelRect f = r.footprint(lookingForward(), cam, SemanticClass::Person);
  r.render(lookingForward(), cam, Renderer::Pass::Labels, part, true, &f);
  ASSERT_EQ(part.rgba.size(), whole.rgba.size());
  ASSERT_EQ(part.depth_m.size(), whole.depth_m.size());
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * cam.width + x;
      if (x >= f.x0 && x < f.x1 && y >= f.y0 && y < f.y1) {
        ASSERT_EQ(std::memcmp(&part.rgba[4 * i], &whole.rgba[4 * i], 4), 0) << x << "," << y;
        ASSERT_EQ(part.depth_m[i], whole.depth_m[i]) << x << "," << y;
      } else {
        ASSERT_EQ(part.labelAt(x, y).cls, SemanticClass::None) << x << "," << y;
        ASSERT_TRUE(std::isinf(part.depth_m[i])) << x << "," << y;
      }
    }
  // The next whole render is whole again (the rectangle does not stick).
  RenderOutput again;
  r.render(lookingForward(), cam, Renderer::Pass::Labels, again);
  EXPECT_EQ(again.rgba, whole.rgba);
}

namespace {
// Class of each pixel of an RGB24 labels image.
std::vector<std::uint8_t> classes(const std::vector<std::uint8_t>& rgb) {
  std::vector<std::uint8_t> c(rgb.size() / 3);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = rgb[3 * i];
  return c;
}
std::size_t differing(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return n;
}
// A 120,000-triangle prop (level 0) with a wall behind it, and an RGB24 canvas.
struct HeavyScene {
  Renderer r;
  CameraModel cam;
  HeavyScene() {
    r.addMesh(boxMesh(Eigen::Vector3d(0.2, 100, 100), Eigen::Vector3d(12, 0, 0)), {1, 1, 1},
              {SemanticClass::Wall, 0, 0});
    r.addMesh(sphereMesh(0.8, Eigen::Vector3d::Zero(), 201, 300, 0.06), {0.7f, 0.7f, 0.7f}, {SemanticClass::Prop, 3, 0});
    cam.width = 424;
  }
  void place(double x) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translate(Eigen::Vector3d(x, 0, 0));
    r.setPose(1, T);
  }
  std::vector<std::uint8_t> rgb(Renderer::Pass pass, Detail detail, int row_px = 0) {
    const int row = row_px > 0 ? row_px : cam.width;
    std::vector<std::uint8_t> img(static_cast<std::size_t>(row) * cam.height * 3, 77);
    r.renderRgb(lookingForward(), cam, pass, img.data(), 3 * static_cast<std::size_t>(row), detail);
    return img;
  }
};
}  // namespace

// renderRgb is render()'s picture, written top row first into a wider image, untouched
// outside its columns; edge pixels may differ by the fill rule of the flipped raster.
TEST(Renderer, RenderRgbIsTheSamePictureWrittenInPlace) {
  HeavyScene s;
  s.place(3.0);
  RenderOutput out;
  s.r.render(lookingForward(), s.cam, Renderer::Pass::Labels, out, false);
  const int row = s.cam.width + 10;
  const std::vector<std::uint8_t> img = s.rgb(Renderer::Pass::Labels, Detail::Exact, row);
  std::size_t differ = 0, prop = 0;
  for (int y = 0; y < s.cam.height; ++y) {
    for (int x = 0; x < s.cam.width; ++x) {
      const std::uint8_t* p = &img[3 * (static_cast<std::size_t>(y) * row + x)];
      differ += p[0] != static_cast<std::uint8_t>(out.labelAt(x, y).cls);
      prop += out.labelAt(x, y).cls == SemanticClass::Prop;
    }
    for (int x = s.cam.width; x < row; ++x) ASSERT_EQ(img[3 * (static_cast<std::size_t>(y) * row + x)], 77);
  }
  EXPECT_GT(prop, 5000u);
  EXPECT_LT(differ, prop / 100) << differ << " of " << prop;
}

// Screen detail draws a far large mesh from a coarser copy: the picture barely changes;
// near the camera it draws the mesh itself. Exact never uses a copy.
TEST(Renderer, ScreenDetailUsesCoarserCopiesOnlyWhereTheyAreSmallOnScreen) {
  HeavyScene s;
  s.place(6.0);
  const auto exact = classes(s.rgb(Renderer::Pass::Labels, Detail::Exact));
  const auto screen = classes(s.rgb(Renderer::Pass::Labels, Detail::Screen));
  const std::size_t prop = static_cast<std::size_t>(std::count(exact.begin(), exact.end(),
                                                               static_cast<std::uint8_t>(SemanticClass::Prop)));
  ASSERT_GT(prop, 2000u);
  const std::size_t changed = differing(exact, screen);
  EXPECT_GT(changed, 0u);            // a copy was drawn
  EXPECT_LT(changed, prop * 5 / 100) << changed << " of " << prop;
  EXPECT_EQ(s.rgb(Renderer::Pass::Lit, Detail::Exact), s.rgb(Renderer::Pass::Lit, Detail::Exact));  // repeatable
  // The copy is shaded from its vertex normals: where both pictures show the mesh, the
  // brightness is the exact picture's to about 13 levels of 255 on average (flat-shaded
  // copies: about 12; the ripples' fine shading is what the copy loses).
  const std::vector<std::uint8_t> lit_exact = s.rgb(Renderer::Pass::Lit, Detail::Exact);
  const std::vector<std::uint8_t> lit_screen = s.rgb(Renderer::Pass::Lit, Detail::Screen);
  double sum = 0;
  std::size_t both = 0;
  for (std::size_t i = 0; i < exact.size(); ++i)
    if (exact[i] == static_cast<std::uint8_t>(SemanticClass::Prop) && screen[i] == exact[i]) {
      sum += std::abs(lit_exact[3 * i] - lit_screen[3 * i]);
      ++both;
    }
  ASSERT_GT(both, prop / 2);
  EXPECT_LT(sum / both, 16.0);

  s.place(1.2);  // 0.35 m from the camera: a cube of the finest copy would span ~20 pixels
  EXPECT_EQ(s.rgb(Renderer::Pass::Labels, Detail::Screen), s.rgb(Renderer::Pass::Labels, Detail::Exact));
  EXPECT_EQ(s.rgb(Renderer::Pass::Lit, Detail::Screen), s.rgb(Renderer::Pass::Lit, Detail::Exact));
}

// One draw into two colour buffers gives the two passes' pictures byte for byte: the mesh
// itself and its coarser copies, near and far, culled or not, in a wider image.
TEST(Renderer, RenderRgbPairIsTheLitAndTheLabelsPictureInOneDraw) {
  HeavyScene s;
  const int row = s.cam.width + 6;
  const std::size_t bytes = static_cast<std::size_t>(row) * s.cam.height * 3;
  for (const double x : {1.2, 3.0, 6.0})
    for (const Detail detail : {Detail::Exact, Detail::Screen}) {
      s.place(x);
      std::vector<std::uint8_t> lit(bytes, 77), labels(bytes, 77);
      s.r.renderRgbPair(lookingForward(), s.cam, lit.data(), labels.data(), 3 * static_cast<std::size_t>(row), detail);
      EXPECT_EQ(lit, s.rgb(Renderer::Pass::Lit, detail, row)) << x;
      EXPECT_EQ(labels, s.rgb(Renderer::Pass::Labels, detail, row)) << x;
      const auto c = classes(labels);
      EXPECT_GT(std::count(c.begin(), c.end(), static_cast<std::uint8_t>(SemanticClass::Prop)), 2000) << x;
    }
  // The single-pass renders after a pair are as before it.
  RenderOutput before, after;
  s.r.render(lookingForward(), s.cam, Renderer::Pass::Labels, before);
  std::vector<std::uint8_t> lit(bytes), labels(bytes);
  s.r.renderRgbPair(lookingForward(), s.cam, lit.data(), labels.data(), 3 * static_cast<std::size_t>(row),
                    Detail::Screen);
  s.r.render(lookingForward(), s.cam, Renderer::Pass::Labels, after);
  EXPECT_EQ(before.rgba, after.rgba);
  EXPECT_EQ(before.depth_m, after.depth_m);
}

TEST(Renderer, VisibleFacingCullsOnlyClosedSolidsSeenFromOutsideTheNearPlane) {
  EXPECT_EQ(visibleFacing(Closure::Open, 5.0, 0.1, false), Facing::All);
  EXPECT_EQ(visibleFacing(Closure::Outward, 5.0, 0.1, false), Facing::Ccw);
  EXPECT_EQ(visibleFacing(Closure::Outward, 5.0, 0.1, true), Facing::Cw);
  EXPECT_EQ(visibleFacing(Closure::Inward, 5.0, 0.1, false), Facing::Cw);
  EXPECT_EQ(visibleFacing(Closure::Inward, 5.0, 0.1, true), Facing::Ccw);
  EXPECT_EQ(visibleFacing(Closure::Outward, 0.0, 0.1, false), Facing::All);   // camera in its box
  EXPECT_EQ(visibleFacing(Closure::Outward, 0.08, 0.1, false), Facing::All);  // the near plane may cut it
}

namespace {
// Solids wound either way in front of a wall, and a closed room around them: what Screen
// detail draws of them with their back faces culled against every triangle drawn.
struct SolidsScene {
  Renderer r;
  CameraModel cam;
  explicit SolidsScene(bool room) {
    r.addMesh(boxMesh(Eigen::Vector3d(0.2, 100, 100), Eigen::Vector3d(12, 0, 0)), {1, 1, 1},
              {SemanticClass::Wall, 0, 0});
    r.addMesh(sphereMesh(0.6, Eigen::Vector3d(3, 0.8, 0.1), 24, 32, 0.05), {0.7f, 0.7f, 0.7f},
              {SemanticClass::Prop, 3, 0});
    TriangleMesh inward = sphereMesh(0.5, Eigen::Vector3d(2.5, -0.7, -0.2), 24, 32, 0.05);
    for (auto& t : inward.triangles) std::swap(t[1], t[2]);
    r.addMesh(inward, {0.4f, 0.8f, 0.4f}, {SemanticClass::Prop, 4, 1});
    r.addMesh(boxMesh(Eigen::Vector3d(0.5, 0.4, 0.3), Eigen::Vector3d(1.5, 0, -0.4)), {0.9f, 0.5f, 0.2f},
              {SemanticClass::Prop, 5, 2});
    if (room)  // the camera inside a closed box: its walls are seen from within
      r.addMesh(boxMesh(Eigen::Vector3d(8, 6, 5), Eigen::Vector3d(2, 0, 0)), {0.5f, 0.5f, 0.6f},
                {SemanticClass::Wall, 1, 0});
    cam.width = 424;
  }
  std::vector<std::uint8_t> rgb(Renderer::Pass pass, Detail detail) {
    std::vector<std::uint8_t> img(static_cast<std::size_t>(cam.width) * cam.height * 3, 77);
    r.renderRgb(lookingForward(), cam, pass, img.data(), 3 * static_cast<std::size_t>(cam.width), detail);
    return img;
  }
};
}  // namespace

// Culling the far side of closed solids leaves the picture as it was: spheres wound either
// way, a box, and the walls of a closed room the camera stands in (not culled: the camera is
// inside their box).
TEST(Renderer, ScreenDetailCullsTheHiddenSideOfSolidsWithoutChangingThePicture) {
  for (const bool room : {false, true}) {
    SolidsScene s(room);
    for (const auto pass : {Renderer::Pass::Lit, Renderer::Pass::Labels}) {
      const std::vector<std::uint8_t> exact = s.rgb(pass, Detail::Exact);
      const std::vector<std::uint8_t> screen = s.rgb(pass, Detail::Screen);
      std::size_t differ = 0;
      for (std::size_t i = 0; i < exact.size(); i += 3) differ += std::memcmp(&screen[i], &exact[i], 3) != 0;
      // Labels: the same. Lit: a pixel or two where a front and a back triangle meet at the
      // same depth (culling the wrong side changes 20,000).
      EXPECT_LE(differ, pass == Renderer::Pass::Lit ? 10u : 0u) << "room " << room;
      if (pass == Renderer::Pass::Labels) {
        const auto c = classes(exact);
        EXPECT_GT(std::count(c.begin(), c.end(), static_cast<std::uint8_t>(SemanticClass::Prop)), 3000);
        EXPECT_EQ(std::count(c.begin(), c.end(), static_cast<std::uint8_t>(SemanticClass::None)), 0);  // walls behind
      }
    }
  }
}
