#include "engine/video_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "../support/mp4_probe.hpp"
#include "engine/errors.hpp"
#include "../support/temp_file.hpp"

using namespace adit;

TEST(VideoWriter, WritesAnMp4ThatLibavformatDecodes) {
  const std::string path = test::tempPath("video.mp4");
  {
    VideoWriter v(path, 320, 240, 30);
    std::vector<std::uint8_t> rgb(320 * 240 * 3);
    for (int f = 0; f < 45; ++f) {
      for (std::size_t i = 0; i < rgb.size(); ++i) rgb[i] = static_cast<std::uint8_t>((i / 3 + f * 7) % 251);
      v.addFrame(rgb.data());
    }
    v.close();
    EXPECT_EQ(v.frames(), 45);
  }
  const test::Mp4Info info = test::probeMp4(path);
  EXPECT_EQ(info.codec, "h264");
  EXPECT_EQ(info.width, 320);
  EXPECT_EQ(info.height, 240);
  EXPECT_EQ(info.frames, 45);
  EXPECT_NEAR(info.fps, 30.0, 1e-6);
}

// The encoder runs on its own thread: a frame is the caller's buffer as it was when
// addFrame returned, in order, however soon the caller overwrites it.
TEST(VideoWriter, EachFrameIsTheBufferAsHandedOverInOrder) {
  const std::string path = test::tempPath("video_order.mp4");
  const int n = 40;
  {
    VideoWriter v(path, 320, 240, 30);
    std::vector<std::uint8_t> rgb(320 * 240 * 3);
    for (int f = 0; f < n; ++f) {
      std::fill(rgb.begin(), rgb.end(), static_cast<std::uint8_t>(20 + 5 * f));  // grey, brighter each frame
      v.addFrame(rgb.data());
      std::fill(rgb.begin(), rgb.end(), 0);  // at once: must not reach the file
    }
    v.close();
  }
  const test::Mp4Info info = test::probeMp4(path);
  ASSERT_EQ(info.frames, n);
  ASSERT_EQ(info.mean_luma.size(), static_cast<std::size_t>(n));
  // Limited-range BT.601 luma of grey g: 16 + 219 g / 255.
  for (int f = 0; f < n; ++f) EXPECT_NEAR(info.mean_luma[f], 16 + 219.0 * (20 + 5 * f) / 255, 2.0) << "frame " << f;
  std::filesystem::remove(path);
}

TEST(VideoWriter, UnwritablePathOrOddSizeIsAnInputError) {
  EXPECT_THROW(VideoWriter("/nonexistent/dir/x.mp4", 320, 240, 30), InputError);
  EXPECT_THROW(VideoWriter("/tmp/x.mp4", 321, 240, 30), InputError);
}
