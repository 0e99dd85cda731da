#include "engine/video_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

#include <cerrno>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "engine/errors.hpp"
#include "engine/yuv420.hpp"

namespace adit {
namespace {
std::string avError(int e) {
  char buf[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(e, buf, sizeof buf);
  return buf;
}
}  // namespace

struct VideoWriter::Impl {
  AVFormatContext* fmt = nullptr;
  AVCodecContext* enc = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  int width = 0, height = 0, count = 0;
  bool open = false, complete = false;
  std::string path, part;  // the file, and the name it is written under until complete

  // The encoder thread: the caller copies a frame into a free slot and goes on; the thread
  // converts, encodes and writes the slots in order. Two slots: composing frame n + 1
  // overlaps encoding frame n, and a caller faster than the encoder waits for it.
  static constexpr int kSlots = 2;
  std::vector<std::uint8_t> slots[kSlots];
  std::mutex mu;
  std::condition_variable cv;
  long queued = 0, done = 0;  // frames handed over, frames encoded (slot = number % kSlots)
  bool stop = false;
  std::exception_ptr error;  // the encoder thread's failure, rethrown to the caller
  std::thread worker;

  void encodeLoop() {
    while (true) {
      long n;
      {
        std::unique_lock<std::mutex> lock(mu);
        cv.wait(lock, [&] { return stop || queued > done; });
        if (queued == done) return;  // stopped, nothing left
        n = done;
      }
      try {
        encode(slots[n % kSlots].data(), n);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        error = std::current_exception();
        done = queued;  // drop the rest: the file is lost anyway
        cv.notify_all();
        return;
      }
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      cv.notify_all();
    }
  }

  void encode(const std::uint8_t* rgb24, long pts) {
    av_frame_make_writable(frame);
    rgb24ToYuv420(
        rgb24, width, height,
        {frame->data[0], frame->data[1], frame->data[2], frame->linesize[0], frame->linesize[1], frame->linesize[2]});
    frame->pts = pts;
    const int r = avcodec_send_frame(enc, frame);
    if (r < 0) throw std::runtime_error("video encoding failed: " + avError(r));
    drain();
    checkIo();
  }

  // Waits until the encoder thread has nothing left and stops it; rethrows its failure.
  void finishWorker() {
    if (worker.joinable()) {
      {
        std::lock_guard<std::mutex> lock(mu);
        stop = true;
      }
      cv.notify_all();
      worker.join();
    }
    rethrow();
  }
  void rethrow() {
    std::lock_guard<std::mutex> lock(mu);
    if (error) std::rethrow_exception(error);
  }

  void drain() {
    while (true) {
      const int r = avcodec_receive_packet(enc, packet);
      if (r == AVERROR(EAGAIN) || r == AVERROR_EOF) return;
      if (r < 0) throw std::runtime_error("video encoding failed: " + avError(r));
      // Every frame lasts one tick: without it the MP4's edit list ends at the last frame's
      // start and players (and libavformat) drop that frame.
      if (packet->duration == 0) packet->duration = 1;
      av_packet_rescale_ts(packet, enc->time_base, stream->time_base);
      packet->stream_index = stream->index;
      const int w = av_interleaved_write_frame(fmt, packet);
      if (w < 0) failed(w);
    }
  }

  // A write refused by the OS (libav reports errno as AVERROR(errno)).
  [[noreturn]] void failed(int av_err) const {
    if (av_err < 0 && -av_err < 4096) throwIo("cannot write the video", path, -av_err);
    throw IoError("cannot write the video " + path + ": " + avError(av_err));
  }
  void checkIo() const {
    if (fmt != nullptr && fmt->pb != nullptr && fmt->pb->error < 0) failed(fmt->pb->error);
  }

  ~Impl() {
    try {
      finishWorker();
    } catch (...) {}
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&enc);
    if (fmt != nullptr) {
      if (fmt->pb != nullptr) avio_closep(&fmt->pb);
      avformat_free_context(fmt);
    }
    if (!complete && !part.empty()) std::remove(part.c_str());  // never leave a cut file
  }
};

VideoWriter::VideoWriter(const std::string& path, int width, int height, int fps) : impl_(std::make_unique<Impl>()) {
  Impl& v = *impl_;
  av_log_set_level(AV_LOG_ERROR);  // x264's banner and statistics are not for our users
  if (width < 16 || height < 16 || width % 2 || height % 2)
    throw InputError("video size " + std::to_string(width) + "x" + std::to_string(height) +
                     ": width and height must be even and at least 16");
  v.width = width;
  v.height = height;
  avformat_alloc_output_context2(&v.fmt, nullptr, "mp4", path.c_str());
  if (v.fmt == nullptr) throw InputError("--video " + path + ": cannot create an MP4 container");
  const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
  if (codec == nullptr) codec = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (codec == nullptr) throw InputError("--video: no H.264 encoder in this libavcodec");
  v.stream = avformat_new_stream(v.fmt, nullptr);
  v.enc = avcodec_alloc_context3(codec);
  v.enc->width = width;
  v.enc->height = height;
  v.enc->time_base = AVRational{1, fps};
  v.enc->framerate = AVRational{fps, 1};
  v.enc->pix_fmt = AV_PIX_FMT_YUV420P;
  v.enc->gop_size = 2 * fps;
  if (v.fmt->oformat->flags & AVFMT_GLOBALHEADER) v.enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  // One x264 thread, this writer's own: with its default frame threads (1.5 per core) the
  // encoder took turns with the composer on two cores (bench_render, 3 runs alternating:
  // compose + encode sustained 7.1 ms a frame against 7.7; x264 alone 4.6 ms, under the
  // 6.4 of composing).
  v.enc->thread_count = 1;
  av_opt_set(v.enc->priv_data, "preset", "veryfast", 0);
  av_opt_set(v.enc->priv_data, "crf", "23", 0);
  int r = avcodec_open2(v.enc, codec, nullptr);
  if (r < 0) throw InputError("--video: cannot open the H.264 encoder: " + avError(r));
  avcodec_parameters_from_context(v.stream->codecpar, v.enc);
  v.stream->time_base = v.enc->time_base;
  v.path = path;
  v.part = path + ".part";
  r = avio_open(&v.fmt->pb, v.part.c_str(), AVIO_FLAG_WRITE);
  if (r < 0) throw InputError("--video " + path + ": cannot write the file: " + avError(r));
  r = avformat_write_header(v.fmt, nullptr);
  if (r < 0) throw InputError("--video " + path + ": cannot write the MP4 header: " + avError(r));
  v.open = true;
  v.frame = av_frame_alloc();
  v.frame->format = AV_PIX_FMT_YUV420P;
  v.frame->width = width;
  v.frame->height = height;
  av_frame_get_buffer(v.frame, 0);
  v.packet = av_packet_alloc();
  for (auto& slot : v.slots) slot.resize(static_cast<std::size_t>(width) * height * 3);
  v.worker = std::thread([&v] { v.encodeLoop(); });
}

VideoWriter::~VideoWriter() {
  try {
    close();
  } catch (...) {}
}

void VideoWriter::addFrame(const std::uint8_t* rgb24) {
  Impl& v = *impl_;
  if (!v.open) throw std::logic_error("VideoWriter: frame after close");
  long n;
  {
    std::unique_lock<std::mutex> lock(v.mu);
    v.cv.wait(lock, [&] { return v.queued - v.done < Impl::kSlots || v.error; });
    if (v.error) std::rethrow_exception(v.error);
    n = v.queued;
  }
  // Slot n % kSlots is free: the thread has encoded frame n - kSlots and does not touch it.
  std::memcpy(v.slots[n % Impl::kSlots].data(), rgb24, v.slots[0].size());
  {
    std::lock_guard<std::mutex> lock(v.mu);
    ++v.queued;
  }
  v.cv.notify_all();
  ++v.count;
}

void VideoWriter::close() {
  Impl& v = *impl_;
  if (!v.open) return;
  v.open = false;
  v.finishWorker();
  avcodec_send_frame(v.enc, nullptr);
  v.drain();
  int r = av_write_trailer(v.fmt);
  if (r < 0) v.failed(r);
  v.checkIo();
  r = avio_closep(&v.fmt->pb);
  if (r < 0) v.failed(r);
  if (std::rename(v.part.c_str(), v.path.c_str()) != 0) throwIo("cannot write the video", v.path, errno);
  v.complete = true;
}

int VideoWriter::frames() const { return impl_->count; }

}  // namespace adit
