#pragma once
// Debian's ffprobe and ffmpeg (package ffmpeg, scripts/debian-packages.txt) reading the videos the
// lip-sync tests write, as a player would.

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

namespace facecap::test {

// ffprobe's streams of `mp4` (codec_type, codec_name, width, height, nb_read_frames counted by
// decoding, duration, sample_rate), as a JSON array; adds a test failure and returns an empty array
// when ffprobe is missing or fails.
nlohmann::json probe_streams(const std::filesystem::path& mp4);
// The first stream of `type` ("video", "audio") in probe_streams' array, or null.
nlohmann::json stream_of(const nlohmann::json& streams, const std::string& type);
// A stream's duration in seconds (0 when it has none).
double duration_of(const nlohmann::json& stream);
// Frame `index` of `mp4` as ffmpeg decodes it, through the PNG `png`; empty on failure.
cv::Mat extract_frame(const std::filesystem::path& mp4, int index, const std::filesystem::path& png);

}  // namespace facecap::test
