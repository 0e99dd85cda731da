#pragma once
// A 5 x 7 bitmap font for overlays on RGB24 images (upper case, digits, common punctuation;
// lower case is drawn as upper case, anything else as a space).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace adit {

struct Image {  // RGB24, top row first
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
  void resize(int w, int h) {
    width = w;
    height = h;
    rgb.assign(static_cast<std::size_t>(w) * h * 3, 0);
  }
  std::uint8_t* at(int x, int y) { return &rgb[3 * (static_cast<std::size_t>(y) * width + x)]; }
};

// Draws text with its top-left corner at (x, y), each font pixel scale x scale, with a dark
// shadow so it reads on any background. Returns the x after the last character.
int drawText(Image& img, int x, int y, const std::string& text, int scale, std::array<std::uint8_t, 3> colour);
int textWidth(const std::string& text, int scale);

}  // namespace adit
