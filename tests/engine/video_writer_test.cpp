#include "engine/video_writer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "../support/mp4_probe.hpp"
#include "engine/errors.hpp"

using namespace adit;

TEST(VideoWriter, WritesAnMp4ThatLibavformatDecodes) {
  const std::string path =
      (std::filesystem::temp_directory_path() / ("adit_video_" + std::to_string(::getpid()) + ".mp4")).string();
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

TEST(VideoWriter, UnwritablePathOrOddSizeIsAnInputError) {
  EXPECT_THROW(VideoWriter("/nonexistent/dir/x.mp4", 320, 240, 30), InputError);
  EXPECT_THROW(VideoWriter("/tmp/x.mp4", 321, 240, 30), InputError);
}
