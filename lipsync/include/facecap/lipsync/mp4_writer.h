#pragma once
// An MP4 file of BGR frames, H.264 (libx264 through FFmpeg's libavcodec) with, when there is audio,
// that audio as AAC (FFmpeg's own encoder) in the same file. The file is assembled in memory and
// written atomically (core/file_io.h) when it is finished, so an interrupted run leaves no half
// video. FFmpeg's log is silenced: failures come back as facecap::Error.

#include <filesystem>
#include <memory>

#include <opencv2/core.hpp>

#include "facecap/lipsync/audio.h"

namespace facecap::lipsync {

struct Mp4Settings {
  int width = 512, height = 512;  // even, 16..4096 (H.264's 4:2:0 chroma halves both)
  double fps = 30;                // frames per second, (0, 240]; kept as the nearest fraction (29.97 as 2997/100)
  int crf = 18;                   // x264's constant rate factor, 0 (lossless) .. 51; 18 looks lossless to most eyes
  bool IsValid(std::string* error) const;
};

class Mp4Writer {
 public:
  // Opens the encoders; `audio` (copied, may be null) is encoded at once and muxed beside the
  // frames, resampled when AAC does not take its rate. Throws facecap::Error naming `path`: usage
  // for invalid settings, inconsistent for audio without samples, io when FFmpeg lacks an
  // encoder or refuses the settings.
  Mp4Writer(const std::filesystem::path& path, const Mp4Settings& settings, const Audio* audio);
  ~Mp4Writer();
  Mp4Writer(const Mp4Writer&) = delete;
  Mp4Writer& operator=(const Mp4Writer&) = delete;

  // Appends one frame (CV_8UC3 BGR of the settings' size) shown for 1/fps seconds. Throws
  // facecap::Error: internal for a frame of another size or type, io when encoding fails.
  void add_frame(const cv::Mat& bgr);
  int frames_added() const;

  // Flushes the encoders, finishes the file and writes it atomically. Throws facecap::Error (io).
  // Without it (an exception on the way) nothing is written.
  void finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace facecap::lipsync
