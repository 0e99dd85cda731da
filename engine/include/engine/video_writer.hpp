#pragma once
// H.264 in MP4 through libavformat/libavcodec (libx264), constant frame rate.
#include <cstdint>
#include <memory>
#include <string>

namespace adit {

class VideoWriter {
 public:
  // Throws InputError if the file cannot be created or no H.264 encoder is available.
  VideoWriter(const std::string& path, int width, int height, int fps);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void addFrame(const std::uint8_t* rgb24);  // width * height * 3 bytes, top row first
  void close();                              // flushes the encoder and writes the trailer
  int frames() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace adit
