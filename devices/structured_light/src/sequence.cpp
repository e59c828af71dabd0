// Pattern sequences: building, rendering, validating, and the sequence.json file.
#include "facecap/structured_light/sequence.h"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::structured_light {
namespace {

constexpr const char* kFormat = "facecap-sl-sequence";
constexpr int kVersion = 1;
constexpr int kVersionWithExposure = 2;  // version 1 plus the "exposure" object

const std::map<std::string, PatternKind>& kinds_by_name() {
  static const std::map<std::string, PatternKind> m = {
      {"gray_column", PatternKind::gray_column}, {"gray_row", PatternKind::gray_row},
      {"white", PatternKind::white},             {"black", PatternKind::black},
      {"phase_column", PatternKind::phase_column}, {"phase_row", PatternKind::phase_row}};
  return m;
}

bool is_gray(PatternKind k) { return k == PatternKind::gray_column || k == PatternKind::gray_row; }
bool is_phase(PatternKind k) { return k == PatternKind::phase_column || k == PatternKind::phase_row; }

void append_gray(std::vector<PatternFrame>& frames, PatternKind kind, int bits) {
  for (int b = bits - 1; b >= 0; --b) {  // most significant first, as OpenCV orders them
    frames.push_back({kind, b, false});
    frames.push_back({kind, b, true});
  }
}

void append_phase(std::vector<PatternFrame>& frames, PatternKind kind, int steps, int period) {
  for (int n = 0; n < steps; ++n) frames.push_back({kind, -1, false, n, steps, period});
}

}  // namespace

std::string_view to_string(PatternKind kind) noexcept {
  switch (kind) {
    case PatternKind::gray_column: return "gray_column";
    case PatternKind::gray_row: return "gray_row";
    case PatternKind::white: return "white";
    case PatternKind::black: return "black";
    case PatternKind::phase_column: return "phase_column";
    case PatternKind::phase_row: return "phase_row";
  }
  return "unknown";
}

int gray_bits_for(int size) {
  int bits = 0;
  while (bits < 30 && (1 << bits) < size) ++bits;
  return bits;
}

bool SequenceOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (width < 2 || height < 2 || width > 16384 || height > 16384)
    return fail("projector size " + std::to_string(width) + "x" + std::to_string(height) +
                " is outside 2x2 .. 16384x16384");
  if (!gray_columns && !gray_rows) return fail("a sequence needs Gray code for columns, rows or both");
  if (phase_steps != 0) {
    if (phase_steps < 3 || phase_steps > 64) return fail("phase_steps must be 0 (none) or 3 .. 64");
    if (phase_period < 2 || width % phase_period != 0)
      return fail("phase_period " + std::to_string(phase_period) + " does not divide the projector width " +
                  std::to_string(width));
    if (!gray_columns) return fail("column phase shifting needs Gray columns to unwrap it");
    if (phase_rows) {
      if (height % phase_period != 0)
        return fail("phase_period " + std::to_string(phase_period) + " does not divide the projector height " +
                    std::to_string(height));
      if (!gray_rows) return fail("row phase shifting needs Gray rows to unwrap it");
    }
  }
  return true;
}

PatternSequence make_sequence(const SequenceOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "sequence options", why);
  std::vector<PatternFrame> frames;
  if (options.gray_columns) append_gray(frames, PatternKind::gray_column, gray_bits_for(options.width));
  if (options.gray_rows) append_gray(frames, PatternKind::gray_row, gray_bits_for(options.height));
  if (options.white_black) {
    frames.push_back({PatternKind::white});
    frames.push_back({PatternKind::black});
  }
  if (options.phase_steps > 0) {
    append_phase(frames, PatternKind::phase_column, options.phase_steps, options.phase_period);
    if (options.phase_rows) append_phase(frames, PatternKind::phase_row, options.phase_steps, options.phase_period);
  }
  return PatternSequence(options.width, options.height, std::move(frames), "sequence options");
}

PatternSequence opencv_graycode_layout(int width, int height) {
  SequenceOptions o;
  o.width = width;
  o.height = height;
  return make_sequence(o);
}

PatternSequence::PatternSequence(int width, int height, std::vector<PatternFrame> frames, const std::string& source)
    : width_(width), height_(height), frames_(std::move(frames)) {
  auto bad = [&](const std::string& why) { throw Error(ErrorKind::malformed, source, why); };
  if (width < 2 || height < 2 || width > 16384 || height > 16384)
    bad("projector size " + std::to_string(width) + "x" + std::to_string(height) + " is outside 2x2 .. 16384x16384");
  const int max_col_bits = gray_bits_for(width), max_row_bits = gray_bits_for(height);
  std::vector<int> col_seen(static_cast<std::size_t>(max_col_bits) * 2, 0);
  std::vector<int> row_seen(static_cast<std::size_t>(max_row_bits) * 2, 0);
  std::map<std::pair<int, int>, int> phase_seen;  // (kind, step) -> count
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const PatternFrame& f = frames_[i];
    const std::string at = "frame " + std::to_string(i) + ": ";
    if (is_gray(f.kind)) {
      const bool col = f.kind == PatternKind::gray_column;
      const int max_bits = col ? max_col_bits : max_row_bits;
      if (f.bit < 0 || f.bit >= max_bits)
        bad(at + "Gray bit " + std::to_string(f.bit) + " is outside 0.." + std::to_string(max_bits - 1));
      auto& seen = col ? col_seen : row_seen;
      if (seen[static_cast<std::size_t>(f.bit * 2 + (f.inverse ? 1 : 0))]++) bad(at + "repeats a Gray frame");
    } else if (is_phase(f.kind)) {
      const bool col = f.kind == PatternKind::phase_column;
      const int extent = col ? width : height;
      if (f.steps < 3 || f.steps > 64 || f.step < 0 || f.step >= f.steps)
        bad(at + "phase step " + std::to_string(f.step) + " of " + std::to_string(f.steps) + " is impossible");
      if (f.period < 2 || extent % f.period != 0)
        bad(at + "phase period " + std::to_string(f.period) + " does not divide " + std::to_string(extent));
      int& steps = col ? phase_column_steps_ : phase_row_steps_;
      int& period = col ? phase_column_period_ : phase_row_period_;
      if (steps == 0) {
        steps = f.steps;
        period = f.period;
      } else if (steps != f.steps || period != f.period) {
        bad(at + "phase frames of one direction must share steps and period");
      }
      if (phase_seen[{static_cast<int>(f.kind), f.step}]++) bad(at + "repeats a phase step");
    } else {
      if (find(f.kind) != static_cast<int>(i)) bad(at + "repeats the " + std::string(to_string(f.kind)) + " frame");
    }
  }
  // Gray planes must be complete from the most significant down (a decoder needs all of them)
  // and each must come with its inverse (the robust classification compares the two).
  auto count_bits = [&](const std::vector<int>& seen, int max_bits, const char* what) {
    int present = 0;
    for (int b = 0; b < max_bits; ++b) {
      const int p = seen[static_cast<std::size_t>(b * 2)], n = seen[static_cast<std::size_t>(b * 2 + 1)];
      if (p != n) bad(std::string(what) + " Gray bit " + std::to_string(b) + " lacks its pattern or its inverse");
      present += p;
    }
    if (present != 0 && present != max_bits)
      bad(std::string(what) + " Gray code has " + std::to_string(present) + " of the " + std::to_string(max_bits) +
          " bit planes needed");
    return present;
  };
  column_bits_ = count_bits(col_seen, max_col_bits, "column");
  row_bits_ = count_bits(row_seen, max_row_bits, "row");
  if (column_bits_ == 0 && row_bits_ == 0) bad("the sequence has no Gray code");
  if (phase_column_steps_ > 0) {
    if (column_bits_ == 0) bad("column phase shifting needs Gray columns to unwrap it");
    for (int n = 0; n < phase_column_steps_; ++n)
      if (!phase_seen.count({static_cast<int>(PatternKind::phase_column), n}))
        bad("column phase step " + std::to_string(n) + " is missing");
  }
  if (phase_row_steps_ > 0) {
    if (row_bits_ == 0) bad("row phase shifting needs Gray rows to unwrap it");
    for (int n = 0; n < phase_row_steps_; ++n)
      if (!phase_seen.count({static_cast<int>(PatternKind::phase_row), n}))
        bad("row phase step " + std::to_string(n) + " is missing");
  }
}

int PatternSequence::find(PatternKind kind, int bit, bool inverse, int step) const {
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const PatternFrame& f = frames_[i];
    if (f.kind != kind) continue;
    if (is_gray(kind) && (f.bit != bit || f.inverse != inverse)) continue;
    if (is_phase(kind) && f.step != step) continue;
    return static_cast<int>(i);
  }
  return -1;
}

cv::Mat PatternSequence::render(int i) const {
  const PatternFrame& f = frame(i);
  cv::Mat image(height_, width_, CV_8UC1);
  switch (f.kind) {
    case PatternKind::white: image.setTo(255); break;
    case PatternKind::black: image.setTo(0); break;
    case PatternKind::gray_column:
    case PatternKind::gray_row: {
      const bool col = f.kind == PatternKind::gray_column;
      const int n = col ? width_ : height_;
      std::vector<std::uint8_t> line(static_cast<std::size_t>(n));
      for (int x = 0; x < n; ++x) {
        const int gray = x ^ (x >> 1);
        const bool lit = ((gray >> f.bit) & 1) != (f.inverse ? 1 : 0);
        line[static_cast<std::size_t>(x)] = lit ? 255 : 0;
      }
      for (int y = 0; y < height_; ++y) {
        auto* row = image.ptr<std::uint8_t>(y);
        for (int x = 0; x < width_; ++x) row[x] = col ? line[static_cast<std::size_t>(x)] : line[static_cast<std::size_t>(y)];
      }
      break;
    }
    case PatternKind::phase_column:
    case PatternKind::phase_row: {
      const bool col = f.kind == PatternKind::phase_column;
      std::vector<std::uint8_t> line(static_cast<std::size_t>(f.period));
      for (int x = 0; x < f.period; ++x) {
        const double phase = 2.0 * M_PI * x / f.period - 2.0 * M_PI * f.step / f.steps;
        line[static_cast<std::size_t>(x)] = cv::saturate_cast<std::uint8_t>(127.5 + 127.5 * std::cos(phase));
      }
      for (int y = 0; y < height_; ++y) {
        auto* row = image.ptr<std::uint8_t>(y);
        for (int x = 0; x < width_; ++x) row[x] = line[static_cast<std::size_t>((col ? x : y) % f.period)];
      }
      break;
    }
  }
  return image;
}

std::string format_sequence(const PatternSequence& s, const std::optional<SequenceExposure>& exposure) {
  nlohmann::json frames = nlohmann::json::array();
  for (const PatternFrame& f : s.frames()) {
    nlohmann::json j = {{"kind", std::string(to_string(f.kind))}};
    if (is_gray(f.kind)) {
      j["bit"] = f.bit;
      j["inverse"] = f.inverse;
    } else if (is_phase(f.kind)) {
      j["step"] = f.step;
      j["steps"] = f.steps;
      j["period"] = f.period;
    }
    frames.push_back(std::move(j));
  }
  nlohmann::json doc = {{"format", kFormat},
                        {"version", exposure ? kVersionWithExposure : kVersion},
                        {"projector", {{"width", s.width()}, {"height", s.height()}}},
                        {"frames", std::move(frames)}};
  if (exposure)
    doc["exposure"] = {{"exposure_us", exposure->exposure_us}, {"bright_level", exposure->bright_level},
                       {"target_level", exposure->target_level}, {"percentile", exposure->percentile},
                       {"lit_pixels", exposure->lit_pixels},     {"white_frames", exposure->white_frames},
                       {"at_limit", exposure->at_limit}};
  return doc.dump(1) + "\n";
}

namespace {

// The document with its format and version checked.
nlohmann::json parse_sequence_document(const std::string& json_text, const std::string& source) {
  auto bad = [&](const std::string& why) -> void { throw Error(ErrorKind::malformed, source, why); };
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(ErrorKind::malformed, source, std::string("not JSON: ") + e.what());
  }
  if (!doc.is_object()) bad("the top level is not a JSON object");
  if (!doc.contains("format") || !doc["format"].is_string()) bad("no \"format\" string");
  if (doc["format"] != kFormat)
    throw Error(ErrorKind::unsupported_version, source,
                "format is \"" + doc["format"].get<std::string>() + "\", expected \"" + kFormat + "\"");
  if (!doc.contains("version") || !doc["version"].is_number_integer()) bad("no integer \"version\"");
  const long long version = doc["version"].get<long long>();
  if (version != kVersion && version != kVersionWithExposure)
    throw Error(ErrorKind::unsupported_version, source,
                "version " + doc["version"].dump() + " is not one this build reads (1, 2)");
  if (version == kVersionWithExposure && !(doc.contains("exposure") && doc["exposure"].is_object()))
    bad("version 2 needs an \"exposure\" object");
  return doc;
}

}  // namespace

std::optional<SequenceExposure> parse_sequence_exposure(const std::string& json_text, const std::string& source) {
  const nlohmann::json doc = parse_sequence_document(json_text, source);
  if (!doc.contains("exposure")) return std::nullopt;
  const nlohmann::json& e = doc["exposure"];
  auto number = [&](const char* key) {
    if (!e.contains(key) || !e[key].is_number()) throw Error(ErrorKind::malformed, source, std::string("exposure: no number \"") + key + "\"");
    return e[key].get<double>();
  };
  if (!e.contains("at_limit") || !e["at_limit"].is_boolean())
    throw Error(ErrorKind::malformed, source, "exposure: no boolean \"at_limit\"");
  SequenceExposure out;
  out.exposure_us = number("exposure_us");
  out.bright_level = number("bright_level");
  out.target_level = number("target_level");
  out.percentile = number("percentile");
  out.lit_pixels = static_cast<long>(number("lit_pixels"));
  out.white_frames = static_cast<int>(number("white_frames"));
  out.at_limit = e["at_limit"].get<bool>();
  if (!(out.exposure_us > 0)) throw Error(ErrorKind::malformed, source, "exposure: \"exposure_us\" must be positive");
  return out;
}

PatternSequence parse_sequence(const std::string& json_text, const std::string& source) {
  auto bad = [&](const std::string& why) -> void { throw Error(ErrorKind::malformed, source, why); };
  nlohmann::json doc = parse_sequence_document(json_text, source);
  auto get_int = [&](const nlohmann::json& obj, const char* key, const std::string& where) -> int {
    if (!obj.is_object() || !obj.contains(key) || !obj[key].is_number_integer()) bad(where + "no integer \"" + key + "\"");
    const long long v = obj[key].get<long long>();
    if (v < -1000000 || v > 1000000) bad(where + "\"" + key + "\" is out of range");
    return static_cast<int>(v);
  };
  if (!doc.contains("projector")) bad("no \"projector\" object");
  const int width = get_int(doc["projector"], "width", "projector: ");
  const int height = get_int(doc["projector"], "height", "projector: ");
  if (!doc.contains("frames") || !doc["frames"].is_array()) bad("no \"frames\" array");
  std::vector<PatternFrame> frames;
  int i = 0;
  for (const auto& j : doc["frames"]) {
    const std::string where = "frames[" + std::to_string(i++) + "]: ";
    if (!j.is_object() || !j.contains("kind") || !j["kind"].is_string()) bad(where + "no \"kind\" string");
    const auto it = kinds_by_name().find(j["kind"].get<std::string>());
    if (it == kinds_by_name().end()) bad(where + "unknown kind \"" + j["kind"].get<std::string>() + "\"");
    PatternFrame f;
    f.kind = it->second;
    if (is_gray(f.kind)) {
      f.bit = get_int(j, "bit", where);
      if (!j.contains("inverse") || !j["inverse"].is_boolean()) bad(where + "no boolean \"inverse\"");
      f.inverse = j["inverse"].get<bool>();
    } else if (is_phase(f.kind)) {
      f.step = get_int(j, "step", where);
      f.steps = get_int(j, "steps", where);
      f.period = get_int(j, "period", where);
    }
    frames.push_back(f);
  }
  return PatternSequence(width, height, std::move(frames), source);
}

PatternSequence read_sequence(const std::filesystem::path& path) {
  return parse_sequence(read_file(path, std::uintmax_t{16} << 20), path.string());
}

std::optional<SequenceExposure> read_sequence_exposure(const std::filesystem::path& path) {
  return parse_sequence_exposure(read_file(path, std::uintmax_t{16} << 20), path.string());
}

void write_sequence(const PatternSequence& sequence, const std::filesystem::path& path,
                    const std::optional<SequenceExposure>& exposure) {
  write_file_atomic(path, format_sequence(sequence, exposure));
}

}  // namespace facecap::structured_light
