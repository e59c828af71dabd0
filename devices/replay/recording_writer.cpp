// Writing the facecap-recording format (recording.h, docs/formats.md).
#include <cstdio>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/core/image_io.h"
#include "facecap/devices/recording.h"

namespace facecap::devices {
namespace fs = std::filesystem;

namespace {

TriggerSource trigger_from_string(const std::string& name) {
  for (TriggerSource t : {TriggerSource::free_run, TriggerSource::software, TriggerSource::hardware})
    if (to_string(t) == name) return t;
  throw Error(ErrorKind::malformed, name, "unknown trigger source");
}

std::string frame_file_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "frames/%06zu.png", index);
  return name;
}

std::string image_type_name(const cv::Mat& image) {
  switch (image.type()) {
    case CV_8UC1: return "mono8";
    case CV_16UC1: return "mono16";
    case CV_8UC3: return "bgr8";
    default: return {};
  }
}

}  // namespace

nlohmann::json to_json(const FrameMetadata& meta) {
  return {{"sequence", meta.sequence},
          {"device_timestamp_ns", meta.device_timestamp_ns},
          {"clock_domain", meta.clock_domain},
          {"host_arrival_ns", meta.host_arrival_ns},
          {"exposure_us", meta.exposure_us},
          {"gain_db", meta.gain_db},
          {"trigger", std::string(to_string(meta.trigger))},
          {"pixel_format", std::string(to_string(meta.pixel_format))},
          {"pattern_index", meta.pattern_index}};
}

FrameMetadata frame_metadata_from_json(const nlohmann::json& j) {
  try {
    FrameMetadata meta;
    meta.sequence = j.at("sequence").get<std::uint64_t>();
    meta.device_timestamp_ns = j.at("device_timestamp_ns").get<std::int64_t>();
    meta.clock_domain = j.at("clock_domain").get<std::string>();
    meta.host_arrival_ns = j.at("host_arrival_ns").get<std::int64_t>();
    meta.exposure_us = j.at("exposure_us").get<double>();
    meta.gain_db = j.at("gain_db").get<double>();
    meta.trigger = trigger_from_string(j.at("trigger").get<std::string>());
    try {
      meta.pixel_format = pixel_format_from_string(j.at("pixel_format").get<std::string>());
    } catch (const Error& e) {
      throw Error(ErrorKind::malformed, e.subject(), e.problem());
    }
    meta.pattern_index = j.at("pattern_index").get<int>();
    return meta;
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::malformed, "frame metadata", e.what());
  }
}

nlohmann::json to_json(const CameraInfo& info) {
  nlohmann::json formats = nlohmann::json::array();
  for (PixelFormat f : info.pixel_formats) formats.push_back(std::string(to_string(f)));
  return {{"uri", info.uri},
          {"vendor", info.vendor},
          {"model", info.model},
          {"serial", info.serial},
          {"sensor_width", info.sensor_width},
          {"sensor_height", info.sensor_height},
          {"pixel_formats", formats}};
}

RecordingWriter::RecordingWriter(fs::path dir, const CameraInfo& camera) : dir_(std::move(dir)) {
  if (fs::exists(dir_ / "recording.json")) {
    throw Error(ErrorKind::io, dir_.string(), "already holds a recording (recordings are never overwritten)");
  }
  ensure_directory(dir_ / "frames");
  const nlohmann::json manifest = {{"format", kRecordingFormat},
                                   {"version", kRecordingVersion},
                                   {"camera", to_json(camera)},
                                   {"frames", "frames.jsonl"}};
  write_file_atomic(dir_ / "frames.jsonl", "");
  write_file_atomic(dir_ / "recording.json", manifest.dump(2) + "\n");
}

void RecordingWriter::write(const Frame& frame) {
  const std::string type = image_type_name(frame.image);
  if (type.empty() || frame.image.empty()) {
    throw Error(ErrorKind::usage, dir_.string(), "a frame image must be 8-bit grey, 16-bit grey or 8-bit BGR");
  }
  const std::string file = frame_file_name(index_.size());
  write_image(dir_ / file, frame.image);  // PNG: lossless for all three types
  nlohmann::json line = to_json(frame.meta);
  line["file"] = file;
  line["width"] = frame.image.cols;
  line["height"] = frame.image.rows;
  line["image_type"] = type;
  index_.push_back(line.dump());
  // The index only ever names frames whose image is already complete on disk.
  std::string text;
  for (const auto& l : index_) text += l + "\n";
  write_file_atomic(dir_ / "frames.jsonl", text);
}

RecordingCamera::RecordingCamera(std::unique_ptr<Camera> inner, fs::path dir)
    : inner_(std::move(inner)), writer_(std::move(dir), inner_->info()) {}

Frame RecordingCamera::next_frame_device(std::chrono::milliseconds timeout) {
  Frame frame = inner_->next_frame(timeout);
  writer_.write(frame);
  return frame;
}

}  // namespace facecap::devices
