#include "engine/font.hpp"

#include <gtest/gtest.h>

using namespace adit;

TEST(Font, DrawsGlyphPixelsAndAdvancesSixColumnsPerCharacter) {
  Image img;
  img.resize(64, 16);
  const int end = drawText(img, 0, 0, "T1", 1, {255, 255, 255});
  EXPECT_EQ(end, 12);
  EXPECT_EQ(textWidth("T1", 2), 24);
  EXPECT_EQ(img.at(2, 0)[0], 255);  // the bar of the T
  EXPECT_EQ(img.at(2, 6)[0], 255);  // its stem
  EXPECT_EQ(img.at(0, 6)[0], 0);
  Image blank;
  blank.resize(8, 8);
  drawText(blank, 0, 0, "\x01", 1, {255, 255, 255});  // unknown characters draw nothing
  for (auto v : blank.rgb) EXPECT_EQ(v, 0);
}
