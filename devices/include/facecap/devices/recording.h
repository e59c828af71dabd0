#pragma once
// Recording any camera's frames losslessly with their metadata, and playing them back.
//
// The format ("facecap-recording", version 1, docs/formats.md):
//   DIR/recording.json    {"format": "facecap-recording", "version": 1, "camera": {CameraInfo}, ...}
//   DIR/frames.jsonl      one JSON object per frame, in order: file, width, height, and every
//                         FrameMetadata field
//   DIR/frames/NNNNNN.png the frame image as delivered (8/16-bit grey or 8-bit BGR), lossless
// Every file is written atomically, and the index is rewritten after each frame's image is on
// disk, so a recording cut short by a crash is still a valid recording of the frames it lists.
//
// replay://DIR (make_replay_backend) plays a recording back frame for frame with its original
// metadata. It also plays a plain folder of frames (DIR/frames/*.png or DIR/*.png, such as a raw
// scan folder), in file-name order, with sequence = pattern_index = position.
//   replay://DIR?realtime=1   wait between frames as long as the recording did (default: never wait)
//   replay://DIR?loop=1       start again after the last frame (default: the end is a timeout error)

#include <cstddef>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "facecap/devices/backend.h"
#include "facecap/devices/camera.h"

namespace facecap::devices {

inline constexpr const char* kRecordingFormat = "facecap-recording";
inline constexpr int kRecordingVersion = 1;

// Writes one recording. Does not own any camera.
class RecordingWriter {
 public:
  // Creates DIR (and parents). Throws facecap::Error: io (cannot create, or DIR already holds a
  // recording: recordings are never overwritten).
  RecordingWriter(std::filesystem::path dir, const CameraInfo& camera);
  // Appends one frame. Throws facecap::Error (io, or usage for an image type PNG cannot hold).
  void write(const Frame& frame);
  std::size_t frame_count() const noexcept { return index_.size(); }
  const std::filesystem::path& dir() const noexcept { return dir_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::string> index_;  // one JSON line per frame
};

// A Camera that passes everything through to `inner` and records every frame that next_frame()
// or capture() returns. Owns `inner`, and keeps it in the same streaming state as itself.
class RecordingCamera final : public Camera {
 public:
  RecordingCamera(std::unique_ptr<Camera> inner, std::filesystem::path dir);
  CameraInfo info() const override { return inner_->info(); }
  StreamStats stream_stats() const override { return inner_->stream_stats(); }
  std::size_t frames_recorded() const noexcept { return writer_.frame_count(); }

 private:
  void set_exposure_us_device(double v) override { inner_->set_exposure_us(v); }
  void set_gain_db_device(double v) override { inner_->set_gain_db(v); }
  void set_pixel_format_device(PixelFormat f) override { inner_->set_pixel_format(f); }
  void set_trigger_device(TriggerSource t) override { inner_->set_trigger(t); }
  void start_device(int buffer_count) override { inner_->start(buffer_count); }
  Frame next_frame_device(std::chrono::milliseconds timeout) override;
  void stop_device() noexcept override { inner_->stop(); }
  void trigger_software_device() override { inner_->trigger_software(); }

  std::unique_ptr<Camera> inner_;
  RecordingWriter writer_;
};

// JSON form of metadata and camera info, as the recording format holds them.
nlohmann::json to_json(const FrameMetadata& meta);
FrameMetadata frame_metadata_from_json(const nlohmann::json& j);  // throws facecap::Error (malformed)
nlohmann::json to_json(const CameraInfo& info);

// The replay:// backend. Its enumerate() lists nothing (recordings are named, not discovered).
std::unique_ptr<Backend> make_replay_backend();

}  // namespace facecap::devices
