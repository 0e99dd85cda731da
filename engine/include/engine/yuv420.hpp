#pragma once
// RGB24 to planar YUV 4:2:0, BT.601 limited range (what libswscale makes by default and what
// players assume for untagged H.264), in one pass over the image: the video encoder's input.
#include <cstdint>

namespace adit {

struct Yuv420Planes {
  std::uint8_t* y;
  std::uint8_t* u;
  std::uint8_t* v;
  int y_stride, u_stride, v_stride;  // bytes from one row to the next
};

// `rgb` holds width * height pixels, top row first, rows 3 * width bytes apart; width and
// height even. Luma per pixel; chroma from the mean of each 2 x 2 block.
//   Y = 16 + (66 R + 129 G + 25 B) / 256,  U = 128 + (-38 R - 74 G + 112 B) / 256,
//   V = 128 + (112 R - 94 G - 18 B) / 256  (ITU-R BT.601 in 8-bit integers, rounded).
void rgb24ToYuv420(const std::uint8_t* rgb, int width, int height, const Yuv420Planes& out);

}  // namespace adit
