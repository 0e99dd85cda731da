#include "engine/yuv420.hpp"

namespace adit {

void rgb24ToYuv420(const std::uint8_t* rgb, int width, int height, const Yuv420Planes& out) {
  const int row = 3 * width;
  for (int j = 0; j < height; j += 2) {
    const std::uint8_t* a = rgb + static_cast<std::ptrdiff_t>(j) * row;  // rows j and j + 1
    const std::uint8_t* b = a + row;
    std::uint8_t* ya = out.y + static_cast<std::ptrdiff_t>(j) * out.y_stride;
    std::uint8_t* yb = ya + out.y_stride;
    std::uint8_t* u = out.u + static_cast<std::ptrdiff_t>(j / 2) * out.u_stride;
    std::uint8_t* v = out.v + static_cast<std::ptrdiff_t>(j / 2) * out.v_stride;
    for (int i = 0; i < width / 2; ++i) {
      const int p = 6 * i;
      const int r0 = a[p], g0 = a[p + 1], b0 = a[p + 2], r1 = a[p + 3], g1 = a[p + 4], b1 = a[p + 5];
      const int r2 = b[p], g2 = b[p + 1], b2 = b[p + 2], r3 = b[p + 3], g3 = b[p + 4], b3 = b[p + 5];
      // 16.5 * 256 = 4224: the offset and the rounding half in one constant.
      ya[2 * i] = static_cast<std::uint8_t>((66 * r0 + 129 * g0 + 25 * b0 + 4224) >> 8);
      ya[2 * i + 1] = static_cast<std::uint8_t>((66 * r1 + 129 * g1 + 25 * b1 + 4224) >> 8);
      yb[2 * i] = static_cast<std::uint8_t>((66 * r2 + 129 * g2 + 25 * b2 + 4224) >> 8);
      yb[2 * i + 1] = static_cast<std::uint8_t>((66 * r3 + 129 * g3 + 25 * b3 + 4224) >> 8);
      const int rs = r0 + r1 + r2 + r3, gs = g0 + g1 + g2 + g3, bs = b0 + b1 + b2 + b3;
      // Sums of four: divide by 1024; 128.5 * 1024 = 131584 keeps the numerator positive.
      u[i] = static_cast<std::uint8_t>((-38 * rs - 74 * gs + 112 * bs + 131584) >> 10);
      v[i] = static_cast<std::uint8_t>((112 * rs - 94 * gs - 18 * bs + 131584) >> 10);
    }
  }
}

}  // namespace adit
