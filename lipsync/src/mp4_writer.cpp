#include "facecap/lipsync/mp4_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/channel_layout.h>
#include <libavutil/error.h>
#include <libavutil/opt.h>
#include <libswresample/swresample.h>
#include <libswscale/swscale.h>
}

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::lipsync {
namespace {

constexpr int kIoBufferBytes = 1 << 16;

// FFmpeg and x264 print through av_log on stderr; facecap's stderr carries its own one line
// (docs/errors.md), and every failure here is turned into a facecap::Error.
void silence_ffmpeg_log() {
  static std::once_flag once;
  std::call_once(once, [] { av_log_set_level(AV_LOG_QUIET); });
}

std::string av_message(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

// The MP4 being muxed, as a seekable file in memory: the muxer goes back to write box sizes.
struct MemoryFile {
  std::string bytes;
  std::size_t position = 0;

  static int write(void* opaque, std::uint8_t* data, int size) {
    auto* f = static_cast<MemoryFile*>(opaque);
    const auto n = static_cast<std::size_t>(size);
    if (f->position + n > f->bytes.size()) f->bytes.resize(f->position + n);
    std::memcpy(f->bytes.data() + f->position, data, n);
    f->position += n;
    return size;
  }
  static std::int64_t seek(void* opaque, std::int64_t offset, int whence) {
    auto* f = static_cast<MemoryFile*>(opaque);
    const auto size = static_cast<std::int64_t>(f->bytes.size());
    std::int64_t to = 0;
    switch (whence & ~AVSEEK_FORCE) {
      case AVSEEK_SIZE: return size;
      case SEEK_SET: to = offset; break;
      case SEEK_CUR: to = static_cast<std::int64_t>(f->position) + offset; break;
      case SEEK_END: to = size + offset; break;
      default: return AVERROR(EINVAL);
    }
    if (to < 0) return AVERROR(EINVAL);
    f->position = static_cast<std::size_t>(to);
    return to;
  }
};

// AAC takes a fixed list of rates: the audio's own when listed, else 48 kHz.
int aac_rate_for(const AVCodec* codec, int rate) {
  for (const int* r = codec->supported_samplerates; r && *r; ++r)
    if (*r == rate) return rate;
  return 48000;
}

}  // namespace

bool Mp4Settings::IsValid(std::string* error) const {
  std::string why;
  if (width < 16 || height < 16 || width > 4096 || height > 4096 || width % 2 || height % 2)
    why = "the frame must be an even number of pixels, 16 to 4096, on each side (H.264's 4:2:0 chroma)";
  else if (!std::isfinite(fps) || fps <= 0 || fps > 240) why = "fps must be more than 0 and at most 240";
  else if (crf < 0 || crf > 51) why = "crf must be 0 to 51";
  if (error) *error = why;
  return why.empty();
}

struct Mp4Writer::State {
  std::string path;
  Mp4Settings settings;
  MemoryFile file;
  AVFormatContext* format = nullptr;
  AVIOContext* io = nullptr;
  AVCodecContext* video = nullptr;
  AVStream* video_stream = nullptr;
  AVCodecContext* audio = nullptr;
  AVStream* audio_stream = nullptr;
  AVFrame* picture = nullptr;
  SwsContext* to_yuv = nullptr;
  AVPacket* packet = nullptr;
  std::int64_t frames = 0;
  bool finished = false;

  ~State() {
    avcodec_free_context(&video);
    avcodec_free_context(&audio);
    av_frame_free(&picture);
    sws_freeContext(to_yuv);
    av_packet_free(&packet);
    avformat_free_context(format);  // does not close a custom pb: freed below
    if (io) av_freep(&io->buffer);
    avio_context_free(&io);
  }

  void check(int code, const std::string& what) const {
    if (code < 0) throw Error(ErrorKind::io, path, "FFmpeg: " + what + ": " + av_message(code));
  }
  template <typename T>
  T* need(T* allocated, const std::string& what) const {
    if (!allocated) throw Error(ErrorKind::io, path, "FFmpeg: could not allocate " + what);
    return allocated;
  }

  void open_video() {
    const AVCodec* codec = avcodec_find_encoder_by_name("libx264");
    if (!codec) throw Error(ErrorKind::io, path, "FFmpeg's libavcodec has no libx264 H.264 encoder (scripts/debian-packages.txt)");
    video = need(avcodec_alloc_context3(codec), "the H.264 encoder");
    const AVRational rate = av_d2q(settings.fps, 1001000);
    video->width = settings.width;
    video->height = settings.height;
    video->framerate = rate;
    video->time_base = av_inv_q(rate);
    video->pix_fmt = AV_PIX_FMT_YUV420P;
    // Tagged as what swscale writes: BT.601 coefficients, limited range.
    video->colorspace = AVCOL_SPC_SMPTE170M;
    video->color_range = AVCOL_RANGE_MPEG;
    if (format->oformat->flags & AVFMT_GLOBALHEADER) video->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    av_opt_set(video->priv_data, "preset", "medium", 0);
    av_opt_set_int(video->priv_data, "crf", settings.crf, 0);
    check(avcodec_open2(video, codec, nullptr), "opening libx264");
    video_stream = need(avformat_new_stream(format, nullptr), "the video stream");
    video_stream->time_base = video->time_base;
    video_stream->avg_frame_rate = rate;
    check(avcodec_parameters_from_context(video_stream->codecpar, video), "the video stream's parameters");
    picture = need(av_frame_alloc(), "a picture");
    picture->format = video->pix_fmt;
    picture->width = video->width;
    picture->height = video->height;
    check(av_frame_get_buffer(picture, 0), "a picture's buffer");
    to_yuv = need(sws_getContext(settings.width, settings.height, AV_PIX_FMT_BGR24, settings.width, settings.height, AV_PIX_FMT_YUV420P,
                                 SWS_BICUBIC, nullptr, nullptr, nullptr),
                  "the colour conversion");
  }

  void open_audio(int sample_rate) {
    const AVCodec* codec = avcodec_find_encoder(AV_CODEC_ID_AAC);
    if (!codec) throw Error(ErrorKind::io, path, "FFmpeg's libavcodec has no AAC encoder");
    audio = need(avcodec_alloc_context3(codec), "the AAC encoder");
    audio->sample_fmt = AV_SAMPLE_FMT_FLTP;
    audio->sample_rate = aac_rate_for(codec, sample_rate);
    av_channel_layout_default(&audio->ch_layout, 1);
    audio->bit_rate = 96000;
    audio->time_base = {1, audio->sample_rate};
    if (format->oformat->flags & AVFMT_GLOBALHEADER) audio->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    check(avcodec_open2(audio, codec, nullptr), "opening the AAC encoder");
    audio_stream = need(avformat_new_stream(format, nullptr), "the audio stream");
    audio_stream->time_base = audio->time_base;
    check(avcodec_parameters_from_context(audio_stream->codecpar, audio), "the audio stream's parameters");
  }

  // The audio as the encoder's mono float samples at its rate.
  std::vector<float> resampled(const Audio& in) const {
    SwrContext* swr = nullptr;
    check(swr_alloc_set_opts2(&swr, &audio->ch_layout, AV_SAMPLE_FMT_FLTP, audio->sample_rate, &audio->ch_layout, AV_SAMPLE_FMT_S16,
                              in.sample_rate, 0, nullptr),
          "setting up the resampler");
    std::vector<float> out;
    int code = swr_init(swr);
    if (code >= 0) {
      const auto in_count = static_cast<int>(in.samples.size());
      out.resize(static_cast<std::size_t>(av_rescale_rnd(in_count, audio->sample_rate, in.sample_rate, AV_ROUND_UP) + 256));
      std::uint8_t* out_plane[1] = {reinterpret_cast<std::uint8_t*>(out.data())};
      const std::uint8_t* in_plane[1] = {reinterpret_cast<const std::uint8_t*>(in.samples.data())};
      code = swr_convert(swr, out_plane, static_cast<int>(out.size()), in_plane, in_count);
      if (code >= 0) {
        const int converted = code;
        out_plane[0] = reinterpret_cast<std::uint8_t*>(out.data() + converted);
        code = swr_convert(swr, out_plane, static_cast<int>(out.size()) - converted, nullptr, 0);  // the resampler's tail
        if (code >= 0) out.resize(static_cast<std::size_t>(converted + code));
      }
    }
    swr_free(&swr);
    check(code, "resampling the audio");
    return out;
  }

  void encode_audio(const Audio& in) {
    const std::vector<float> samples = resampled(in);
    const bool small_last_frame = audio->codec->capabilities & AV_CODEC_CAP_SMALL_LAST_FRAME;
    const auto frame_size = static_cast<std::size_t>(audio->frame_size);
    for (std::size_t at = 0; at < samples.size(); at += frame_size) {
      const std::size_t n = std::min(frame_size, samples.size() - at);
      AVFrame* frame = need(av_frame_alloc(), "an audio frame");
      frame->format = audio->sample_fmt;
      frame->sample_rate = audio->sample_rate;
      frame->nb_samples = static_cast<int>(small_last_frame ? n : frame_size);
      int code = av_channel_layout_copy(&frame->ch_layout, &audio->ch_layout);
      if (code >= 0) code = av_frame_get_buffer(frame, 0);
      if (code >= 0) {
        auto* plane = reinterpret_cast<float*>(frame->data[0]);
        std::fill(plane, plane + frame->nb_samples, 0.0f);
        std::copy_n(samples.data() + at, n, plane);
        frame->pts = static_cast<std::int64_t>(at);
      }
      if (code < 0) av_frame_free(&frame);
      check(code, "an audio frame");
      try {
        encode(audio, audio_stream, frame);
      } catch (...) {
        av_frame_free(&frame);
        throw;
      }
      av_frame_free(&frame);
    }
    encode(audio, audio_stream, nullptr);
  }

  // Sends `frame` (null: the end) to `ctx` and muxes every packet it gives back.
  void encode(AVCodecContext* ctx, AVStream* stream, AVFrame* frame) {
    check(avcodec_send_frame(ctx, frame), "encoding");
    for (;;) {
      const int code = avcodec_receive_packet(ctx, packet);
      if (code == AVERROR(EAGAIN) || code == AVERROR_EOF) return;
      check(code, "encoding");
      if (ctx == video) packet->duration = 1;  // one frame, in the codec's time base
      av_packet_rescale_ts(packet, ctx->time_base, stream->time_base);
      packet->stream_index = stream->index;
      check(av_interleaved_write_frame(format, packet), "muxing");
    }
  }
};

Mp4Writer::Mp4Writer(const std::filesystem::path& path, const Mp4Settings& settings, const Audio* audio) : state_(std::make_unique<State>()) {
  silence_ffmpeg_log();
  State& s = *state_;
  s.path = path.string();
  s.settings = settings;
  if (std::string why; !settings.IsValid(&why)) throw Error(ErrorKind::usage, s.path, why);
  if (audio && (audio->samples.empty() || audio->sample_rate <= 0)) throw Error(ErrorKind::inconsistent, s.path, "the audio to mux has no samples");
  s.check(avformat_alloc_output_context2(&s.format, nullptr, "mp4", nullptr), "the MP4 muxer");
  s.packet = s.need(av_packet_alloc(), "a packet");
  s.open_video();
  if (audio) s.open_audio(audio->sample_rate);
  auto* buffer = static_cast<unsigned char*>(s.need(av_malloc(kIoBufferBytes), "the output buffer"));
  s.io = avio_alloc_context(buffer, kIoBufferBytes, 1, &s.file, nullptr, &MemoryFile::write, &MemoryFile::seek);
  if (!s.io) av_free(buffer);
  s.need(s.io, "the output");
  s.format->pb = s.io;
  s.format->flags |= AVFMT_FLAG_CUSTOM_IO;
  s.check(avformat_write_header(s.format, nullptr), "writing the MP4 header");
  if (audio) s.encode_audio(*audio);
}

Mp4Writer::~Mp4Writer() = default;

int Mp4Writer::frames_added() const { return static_cast<int>(state_->frames); }

void Mp4Writer::add_frame(const cv::Mat& bgr) {
  State& s = *state_;
  if (s.finished) throw Error(ErrorKind::internal, s.path, "a frame added after the video was finished");
  if (bgr.type() != CV_8UC3 || bgr.cols != s.settings.width || bgr.rows != s.settings.height)
    throw Error(ErrorKind::internal, s.path, "a frame that is not 8-bit BGR of " + std::to_string(s.settings.width) + "x" +
                                                 std::to_string(s.settings.height));
  s.check(av_frame_make_writable(s.picture), "a picture");
  const std::uint8_t* source[1] = {bgr.data};
  const int stride[1] = {static_cast<int>(bgr.step[0])};
  sws_scale(s.to_yuv, source, stride, 0, bgr.rows, s.picture->data, s.picture->linesize);
  s.picture->pts = s.frames++;
  s.encode(s.video, s.video_stream, s.picture);
}

void Mp4Writer::finish() {
  State& s = *state_;
  if (s.finished) return;
  if (s.frames == 0) throw Error(ErrorKind::internal, s.path, "a video without frames");
  s.encode(s.video, s.video_stream, nullptr);
  s.check(av_write_trailer(s.format), "finishing the MP4");
  avio_flush(s.io);
  s.finished = true;
  write_file_atomic(s.path, s.file.bytes);
}

}  // namespace facecap::lipsync
