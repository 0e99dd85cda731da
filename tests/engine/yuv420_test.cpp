#include "engine/yuv420.hpp"

#include <gtest/gtest.h>

extern "C" {
#include <libswscale/swscale.h>
}

#include <cstdlib>
#include <random>
#include <vector>

using namespace adit;

namespace {
struct Planes {
  std::vector<std::uint8_t> y, u, v;
  Planes(int w, int h)
      : y(static_cast<std::size_t>(w) * h), u(static_cast<std::size_t>(w / 2) * (h / 2)), v(u.size()) {}
};
}  // namespace

TEST(Yuv420, BlackWhiteAndRedHaveTheirBt601LimitedRangeValues) {
  const int w = 6, h = 2;
  // Each 2 x 2 block one colour: black, white, red.
  const std::uint8_t colours[3][3] = {{0, 0, 0}, {255, 255, 255}, {255, 0, 0}};
  std::vector<std::uint8_t> rgb(3 * w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) rgb[3 * (y * w + x) + k] = colours[x / 2][k];
  Planes p(w, h);
  rgb24ToYuv420(rgb.data(), w, h, {p.y.data(), p.u.data(), p.v.data(), w, w / 2, w / 2});
  EXPECT_EQ(p.y[0], 16);
  EXPECT_EQ(p.y[w + 3], 235);
  EXPECT_EQ(p.u[0], 128);
  EXPECT_EQ(p.v[0], 128);
  EXPECT_EQ(p.u[1], 128);
  EXPECT_EQ(p.v[1], 128);
  // Red: Y = 16 + 219 * 0.299 = 81.5, Cb = 128 - 112 * 0.299 / 0.886 = 90.2, Cr = 240.
  EXPECT_NEAR(p.y[5], 81.5, 1.0);
  EXPECT_NEAR(p.u[2], 90.2, 1.0);
  EXPECT_EQ(p.v[2], 240);
}

// The encoder used libswscale's conversion before: the same pictures to a level or two.
TEST(Yuv420, AgreesWithLibswscale) {
  const int w = 320, h = 240;
  std::vector<std::uint8_t> rgb(3 * w * h);
  std::mt19937 rng(7);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &rgb[3 * (y * w + x)];
      if (y < h / 2) {  // noise on top, smooth gradients below
        for (int k = 0; k < 3; ++k) p[k] = static_cast<std::uint8_t>(rng());
      } else {
        p[0] = static_cast<std::uint8_t>(255 * x / (w - 1));
        p[1] = static_cast<std::uint8_t>(255 * (y - h / 2) / (h / 2 - 1));
        p[2] = static_cast<std::uint8_t>(255 - 255 * x / (w - 1));
      }
    }
  Planes ours(w, h), ref(w, h);
  rgb24ToYuv420(rgb.data(), w, h, {ours.y.data(), ours.u.data(), ours.v.data(), w, w / 2, w / 2});
  SwsContext* sws =
      sws_getContext(w, h, AV_PIX_FMT_RGB24, w, h, AV_PIX_FMT_YUV420P, SWS_BILINEAR, nullptr, nullptr, nullptr);
  ASSERT_NE(sws, nullptr);
  const std::uint8_t* src[1] = {rgb.data()};
  const int src_stride[1] = {3 * w};
  std::uint8_t* dst[3] = {ref.y.data(), ref.u.data(), ref.v.data()};
  const int dst_stride[3] = {w, w / 2, w / 2};
  sws_scale(sws, src, src_stride, 0, h, dst, dst_stride);
  sws_freeContext(sws);
  // Luma everywhere; chroma where the picture is smooth (below the noise, a row clear of it):
  // libswscale filters chroma over more than each 2 x 2 block, so on noise the two differ.
  auto worst = [](const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b, std::size_t from) {
    int d = 0;
    for (std::size_t i = from; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
    return d;
  };
  EXPECT_LE(worst(ours.y, ref.y, 0), 1);
  const std::size_t smooth = static_cast<std::size_t>(h / 4 + 1) * (w / 2);
  EXPECT_LE(worst(ours.u, ref.u, smooth), 2);
  EXPECT_LE(worst(ours.v, ref.v, smooth), 2);
}
