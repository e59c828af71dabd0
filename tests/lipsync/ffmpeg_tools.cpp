#include "ffmpeg_tools.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "test_support.h"

namespace facecap::test {
namespace fs = std::filesystem;
namespace {

fs::path tool(const std::string& name) {
  for (const char* dir : {"/usr/bin", "/usr/local/bin"})
    if (fs::exists(fs::path(dir) / name)) return fs::path(dir) / name;
  ADD_FAILURE() << name << " is missing: scripts/setup.sh installs Debian's ffmpeg (scripts/debian-packages.txt)";
  return {};
}

}  // namespace

nlohmann::json probe_streams(const fs::path& mp4) {
  const fs::path ffprobe = tool("ffprobe");
  if (ffprobe.empty()) return nlohmann::json::array();
  const auto r = run_process(ffprobe, {"-v", "error", "-count_frames", "-show_entries",
                                       "stream=codec_type,codec_name,width,height,nb_read_frames,duration,sample_rate", "-of", "json",
                                       mp4.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out, nullptr, false).value("streams", nlohmann::json::array());
}

nlohmann::json stream_of(const nlohmann::json& streams, const std::string& type) {
  for (const auto& s : streams)
    if (s.value("codec_type", "") == type) return s;
  return {};
}

double duration_of(const nlohmann::json& stream) {
  return stream.is_object() ? std::stod(stream.value("duration", "0")) : 0.0;
}

cv::Mat extract_frame(const fs::path& mp4, int index, const fs::path& png) {
  const fs::path ffmpeg = tool("ffmpeg");
  if (ffmpeg.empty()) return {};
  const auto r = run_process(ffmpeg, {"-v", "error", "-y", "-i", mp4.string(), "-vf", "select=eq(n\\," + std::to_string(index) + ")",
                                      "-frames:v", "1", png.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return cv::imread(png.string(), cv::IMREAD_COLOR);
}

}  // namespace facecap::test
