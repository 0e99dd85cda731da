#pragma once
// Opens an MP4 with libavformat, decodes every video frame and reports what it found.
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
}

#include <string>
#include <vector>

namespace adit::test {

struct Mp4Info {
  std::string codec;
  int width = 0, height = 0, frames = 0;
  double fps = 0.0;
  std::vector<double> mean_luma;  // per decoded frame, in display order: the mean of its Y plane
};

inline Mp4Info probeMp4(const std::string& path) {
  Mp4Info info;
  AVFormatContext* fmt = nullptr;
  if (avformat_open_input(&fmt, path.c_str(), nullptr, nullptr) < 0) return info;
  avformat_find_stream_info(fmt, nullptr);
  const int s = av_find_best_stream(fmt, AVMEDIA_TYPE_VIDEO, -1, -1, nullptr, 0);
  if (s >= 0) {
    const AVCodecParameters* par = fmt->streams[s]->codecpar;
    const AVCodec* dec = avcodec_find_decoder(par->codec_id);
    AVCodecContext* ctx = avcodec_alloc_context3(dec);
    avcodec_parameters_to_context(ctx, par);
    avcodec_open2(ctx, dec, nullptr);
    info.codec = avcodec_get_name(par->codec_id);
    info.width = par->width;
    info.height = par->height;
    info.fps = av_q2d(fmt->streams[s]->r_frame_rate);
    AVPacket* pkt = av_packet_alloc();
    AVFrame* frame = av_frame_alloc();
    auto receive = [&] {
      while (avcodec_receive_frame(ctx, frame) == 0) {
        ++info.frames;
        double sum = 0;
        for (int y = 0; y < frame->height; ++y)
          for (int x = 0; x < frame->width; ++x) sum += frame->data[0][y * frame->linesize[0] + x];
        info.mean_luma.push_back(sum / (static_cast<double>(frame->width) * frame->height));
      }
    };
    while (av_read_frame(fmt, pkt) >= 0) {
      if (pkt->stream_index == s && avcodec_send_packet(ctx, pkt) == 0) receive();
      av_packet_unref(pkt);
    }
    avcodec_send_packet(ctx, nullptr);
    receive();
    av_frame_free(&frame);
    av_packet_free(&pkt);
    avcodec_free_context(&ctx);
  }
  avformat_close_input(&fmt);
  return info;
}

}  // namespace adit::test
