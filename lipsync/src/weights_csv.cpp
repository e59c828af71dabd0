#include "facecap/lipsync/weights_csv.h"

#include <cstdio>

#include "facecap/core/file_io.h"
#include "facecap/lipsync/model_weights.h"

namespace facecap::lipsync {
namespace {

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) {
    if (c == '"') quoted += '"';
    quoted += c;
  }
  return quoted + '"';
}

// Six significant digits: a weight's float is good to about seven, and a frame's time to the
// microsecond is finer than any frame rate.
std::string number(double value, const char* format) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string csv_text(const WeightTrack& track) {
  std::string out = "time";
  for (const std::string& name : track.targets) out += "," + csv_field(name);
  out += "\n";
  for (std::size_t f = 0; f < track.frames.size(); ++f) {
    out += number(static_cast<double>(f) / track.fps, "%.6f");
    for (float w : track.frames[f]) out += "," + number(w, "%.6g");
    out += "\n";
  }
  return out;
}

}  // namespace

std::string format_weights_csv(const WeightTrack& track) {
  validate_weight_track(track, "weights CSV");
  return csv_text(track);
}

void write_weights_csv(const std::filesystem::path& path, const WeightTrack& track) {
  validate_weight_track(track, path.string());
  write_file_atomic(path, csv_text(track));
}

}  // namespace facecap::lipsync
