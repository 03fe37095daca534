#include "sph/render/mp4_writer.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <stdexcept>
#include <string>
#include <vector>

#include "sph/core/error.hpp"
#include "sph/io/atomic_file.hpp"

namespace sph::render {

struct Mp4Writer::State {
  std::string path;
  io::AtomicOutput out;
  int frame_width = 0, frame_height = 0;  // as given
  int width = 0, height = 0;              // even
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scale = nullptr;
  std::int64_t next_pts = 0;
  bool finished = false;
  std::vector<unsigned char> rgb;

  explicit State(const std::string& p) : path(p), out(p) {}
  ~State() {
    if (scale) sws_freeContext(scale);
    if (packet) av_packet_free(&packet);
    if (frame) av_frame_free(&frame);
    if (codec) avcodec_free_context(&codec);
    if (format) {
      if (format->pb) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
  void check(int status, const char* what) const {
    if (status >= 0) return;
    char text[AV_ERROR_MAX_STRING_SIZE] = {0};
    av_strerror(status, text, sizeof text);
    throw InputError(path, std::string("video: ") + what + ": " + text);
  }
  void drain() {
    while (true) {
      const int status = avcodec_receive_packet(codec, packet);
      if (status == AVERROR(EAGAIN) || status == AVERROR_EOF) return;
      check(status, "encoding");
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), "writing");
    }
  }
};

Mp4Writer::Mp4Writer(const std::string& path, int width, int height, int fps)
    : state_(std::make_unique<State>(path)) {
  auto& s = *state_;
  s.frame_width = width;
  s.frame_height = height;
  s.width = width + (width % 2);
  s.height = height + (height % 2);
  av_log_set_level(AV_LOG_ERROR);  // the encoder's statistics are not the user's business
  s.check(avformat_alloc_output_context2(&s.format, nullptr, "mp4", nullptr), "mp4 container");
  const AVCodec* encoder = avcodec_find_encoder_by_name("libx264");
  if (!encoder) encoder = avcodec_find_encoder(AV_CODEC_ID_MPEG4);
  if (!encoder) throw InputError(path, "no H.264 or MPEG-4 encoder in this FFmpeg");
  s.stream = avformat_new_stream(s.format, nullptr);
  s.codec = avcodec_alloc_context3(encoder);
  if (!s.stream || !s.codec) throw std::bad_alloc();
  s.codec->width = s.width;
  s.codec->height = s.height;
  s.codec->time_base = AVRational{1, fps};
  s.codec->framerate = AVRational{fps, 1};
  s.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  s.codec->gop_size = 12;
  if (std::string(encoder->name) == "libx264") {
    av_opt_set(s.codec->priv_data, "crf", "18", 0);  // visually lossless for figures
    av_opt_set(s.codec->priv_data, "preset", "medium", 0);
  } else {
    s.codec->bit_rate = 8'000'000;
  }
  if (s.format->oformat->flags & AVFMT_GLOBALHEADER) s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  s.check(avcodec_open2(s.codec, encoder, nullptr), "opening the encoder");
  s.check(avcodec_parameters_from_context(s.stream->codecpar, s.codec), "stream parameters");
  s.stream->time_base = s.codec->time_base;
  s.check(avio_open(&s.format->pb, s.out.temporary_path().c_str(), AVIO_FLAG_WRITE), "opening");
  s.check(avformat_write_header(s.format, nullptr), "header");
  s.frame = av_frame_alloc();
  s.packet = av_packet_alloc();
  if (!s.frame || !s.packet) throw std::bad_alloc();
  s.frame->format = s.codec->pix_fmt;
  s.frame->width = s.width;
  s.frame->height = s.height;
  s.check(av_frame_get_buffer(s.frame, 0), "frame buffer");
  s.scale = sws_getContext(s.width, s.height, AV_PIX_FMT_RGB24, s.width, s.height,
                           AV_PIX_FMT_YUV420P, SWS_BICUBIC, nullptr, nullptr, nullptr);
  if (!s.scale) throw InputError(path, "video: no RGB to YUV conversion");
  s.rgb.assign(static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height) * 3, 255);
}

Mp4Writer::~Mp4Writer() = default;

std::string Mp4Writer::encoder() const {
  return state_->codec->codec->name;
}

void Mp4Writer::add(const Canvas& c) {
  auto& s = *state_;
  if (c.width() != s.frame_width || c.height() != s.frame_height)
    throw std::logic_error("Mp4Writer: a frame of " + std::to_string(c.width()) + "x" +
                           std::to_string(c.height()) + " in a video of " +
                           std::to_string(s.frame_width) + "x" + std::to_string(s.frame_height));
  for (int y = 0; y < c.height(); ++y)
    for (int x = 0; x < c.width(); ++x) {
      const Rgb p = c.pixel(x, y);
      unsigned char* q =
          s.rgb.data() + 3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(s.width) +
                              static_cast<std::size_t>(x));
      q[0] = p.r;
      q[1] = p.g;
      q[2] = p.b;
    }
  s.check(av_frame_make_writable(s.frame), "frame");
  const std::uint8_t* planes[1] = {s.rgb.data()};
  const int strides[1] = {3 * s.width};
  sws_scale(s.scale, planes, strides, 0, s.height, s.frame->data, s.frame->linesize);
  s.frame->pts = s.next_pts++;
  s.check(avcodec_send_frame(s.codec, s.frame), "encoding");
  s.drain();
}

void Mp4Writer::finish() {
  auto& s = *state_;
  if (s.finished) return;
  s.check(avcodec_send_frame(s.codec, nullptr), "flushing");
  s.drain();
  s.check(av_write_trailer(s.format), "trailer");
  avio_closep(&s.format->pb);
  s.finished = true;
  s.out.commit();
}

}  // namespace sph::render
