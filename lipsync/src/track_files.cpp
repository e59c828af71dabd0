#include "facecap/lipsync/track_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::lipsync {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Far above any speech track (an hour of phones is a few MB), far below memory.
constexpr std::uintmax_t kMaxTrackBytes = std::uintmax_t{64} << 20;

[[noreturn]] void refuse(const std::string& file, const std::string& problem) {
  throw Error(ErrorKind::malformed, file, problem);
}

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return std::string(s.substr(first, s.find_last_not_of(" \t\r") - first + 1));
}

std::string seconds_text(double s) {
  std::ostringstream out;
  out << s;
  return out.str();
}

std::optional<double> parse_number(const std::string& text) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [at, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || at != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

// ---- JSON -----------------------------------------------------------------------------------

json parse_json(const std::string& text, const std::string& file, const std::string& where) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    refuse(file, where + "is not JSON (" + std::string(e.what()) + ")");
  }
}

double json_seconds(const json& object, const char* key, const std::string& file, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_number()) refuse(file, where + ": '" + key + "' must be a number of seconds");
  return it->get<double>();
}

std::string json_label(const json& object, const char* key, const std::string& file, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end() || !it->is_string() || it->get<std::string>().empty())
    refuse(file, where + ": '" + key + "' must be a non-empty string");
  return it->get<std::string>();
}

const json* json_children(const json& object, const std::string& file, const std::string& where) {
  if (!object.is_object()) refuse(file, where + " is not a JSON object");
  const auto it = object.find("w");
  if (it == object.end()) return nullptr;
  if (!it->is_array()) refuse(file, where + ": 'w' must be an array");
  return &*it;
}

// A word pocketsphinx gives without phones: a silence or a filler ("<sil>", "[NOISE]") is one
// silent unit; a spoken word without phones means the file was aligned to words only.
bool is_silent_word(const std::string& word) {
  return !word.empty() && (word.front() == '<' || word.front() == '[' || word.front() == '+');
}

std::string word_text(const json& word) {
  if (!word.is_object() || !word.contains("t") || !word["t"].is_string()) return "?";
  return word["t"].get<std::string>();
}

void read_utterance(const json& utterance, const std::string& file, int line, PhoneTrack* track) {
  const std::string where = "line " + std::to_string(line);
  const json* words = json_children(utterance, file, where);
  if (!words) return;
  for (const json& word : *words) {
    const std::string word_where = where + ", word '" + word_text(word) + "'";
    const json* phones = json_children(word, file, word_where);
    if (!phones) {
      const std::string text = json_label(word, "t", file, word_where);
      if (!is_silent_word(text))
        refuse(file, word_where +
                         " has no phones (an alignment to words only; pocketsphinx writes phones with -phone_align yes)");
      const double b = json_seconds(word, "b", file, word_where);
      track->units.push_back({b, b + json_seconds(word, "d", file, word_where), "SIL", int(track->units.size()) + 1});
      continue;
    }
    for (const json& phone : *phones) {
      const std::string phone_where = "phone " + std::to_string(track->units.size() + 1);
      if (!phone.is_object()) refuse(file, phone_where + " is not a JSON object");
      const double b = json_seconds(phone, "b", file, phone_where);
      const double d = json_seconds(phone, "d", file, phone_where);
      track->units.push_back({b, b + d, json_label(phone, "t", file, phone_where), int(track->units.size()) + 1});
    }
  }
  const double b = json_seconds(utterance, "b", file, where);
  track->duration_s = std::max(track->duration_s, b + json_seconds(utterance, "d", file, where));
}

// pocketsphinx writes one object per utterance and line; a file someone pretty-printed is one
// JSON value (an object, or an array of utterances).
std::vector<std::pair<int, json>> pocketsphinx_utterances(const std::string& text, const std::string& file) {
  std::vector<std::pair<int, json>> out;
  const json whole = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!whole.is_discarded()) {
    if (whole.is_array())
      for (const json& u : whole) out.emplace_back(1, u);
    else
      out.emplace_back(1, whole);
    return out;
  }
  std::istringstream lines(text);
  std::string line;
  for (int number = 1; std::getline(lines, line); ++number)
    if (!trim(line).empty()) out.emplace_back(number, parse_json(line, file, "line " + std::to_string(number) + " "));
  return out;
}

PhoneTrack parse_pocketsphinx(const std::string& text, const std::string& file) {
  PhoneTrack track;
  track.set = PhoneSet::arpabet;
  track.source = file;
  for (const auto& [line, utterance] : pocketsphinx_utterances(text, file)) read_utterance(utterance, file, line, &track);
  if (track.units.empty()) refuse(file, "holds no phones (pocketsphinx writes them with -phone_align yes)");
  track.duration_s = std::max(track.duration_s, track.units.back().end_s);
  validate_track(track);
  return track;
}

PhoneTrack parse_rhubarb_json(const std::string& text, const std::string& file) {
  const json root = parse_json(text, file, "");
  if (!root.is_object() || !root.contains("mouthCues") || !root["mouthCues"].is_array())
    refuse(file, "has no 'mouthCues' array (a Rhubarb Lip Sync JSON file has one)");
  PhoneTrack track;
  track.set = PhoneSet::rhubarb;
  track.source = file;
  for (const json& cue : root["mouthCues"]) {
    const int position = int(track.units.size()) + 1;
    const std::string where = "cue " + std::to_string(position);
    if (!cue.is_object()) refuse(file, where + " is not a JSON object");
    track.units.push_back({json_seconds(cue, "start", file, where), json_seconds(cue, "end", file, where),
                           json_label(cue, "value", file, where), position});
  }
  if (root.contains("metadata") && root["metadata"].is_object() && root["metadata"].contains("duration"))
    track.duration_s = json_seconds(root["metadata"], "duration", file, "metadata");
  if (!track.units.empty()) track.duration_s = std::max(track.duration_s, track.units.back().end_s);
  validate_track(track);
  return track;
}

// ---- Lines: Rhubarb's TSV and the viseme CSV ---------------------------------------------------

struct TimedLine {
  int line = 0;
  double time = 0;
  std::string label;
};

// Each line's label holds from its time to the next line's; the last line marks the end.
PhoneTrack track_from_lines(const std::vector<TimedLine>& lines, PhoneSet set, const std::string& file) {
  if (lines.empty()) refuse(file, "holds no timed lines");
  PhoneTrack track;
  track.set = set;
  track.source = file;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const TimedLine& l = lines[i];
    if (l.time < 0) refuse(file, "line " + std::to_string(l.line) + ": the time must not be negative");
    if (i > 0 && l.time < lines[i - 1].time)
      refuse(file, "line " + std::to_string(l.line) + ": time " + seconds_text(l.time) + " s is before line " +
                       std::to_string(lines[i - 1].line) + "'s (times go backwards)");
    const double end = i + 1 < lines.size() ? lines[i + 1].time : l.time;
    track.units.push_back({l.time, end, l.label, l.line});
  }
  track.duration_s = lines.back().time;
  validate_track(track);
  return track;
}

// Splits "TIME<sep>LABEL"; `header` is the first field of a header row the format allows.
std::vector<TimedLine> parse_timed_lines(const std::string& text, char separator, const std::string& header,
                                         const std::string& file) {
  std::vector<TimedLine> out;
  std::istringstream lines(text);
  std::string raw;
  for (int number = 1; std::getline(lines, raw); ++number) {
    const std::string line = trim(raw);
    if (line.empty() || line.front() == '#') continue;
    const auto split = separator == '\t' ? line.find_first_of(" \t") : line.find(separator);
    const std::string where = "line " + std::to_string(number);
    if (split == std::string::npos)
      refuse(file, where + ": expected a time and a name separated by " + (separator == '\t' ? "a tab" : "a comma"));
    const std::string time_text = trim(line.substr(0, split));
    const std::string label = trim(line.substr(split + 1));
    const std::optional<double> time = parse_number(time_text);
    if (!time) {
      std::string lower = time_text;
      std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
      if (out.empty() && !header.empty() && lower == header) continue;
      refuse(file, where + ": '" + time_text + "' is not a time in seconds");
    }
    if (label.empty() || label.find(separator) != std::string::npos)
      refuse(file, where + ": expected one name after the time");
    out.push_back({number, *time, label});
  }
  return out;
}

bool extension_is(const fs::path& path, std::string_view ext) {
  std::string e = path.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return e == ext;
}

}  // namespace

PhoneTrack read_pocketsphinx_json(const fs::path& path) {
  return parse_pocketsphinx(read_file(path, kMaxTrackBytes), path.string());
}

PhoneTrack read_rhubarb_json(const fs::path& path) {
  return parse_rhubarb_json(read_file(path, kMaxTrackBytes), path.string());
}

PhoneTrack read_rhubarb_tsv(const fs::path& path) {
  const std::string file = path.string();
  return track_from_lines(parse_timed_lines(read_file(path, kMaxTrackBytes), '\t', "", file), PhoneSet::rhubarb, file);
}

PhoneTrack read_viseme_csv(const fs::path& path) {
  const std::string file = path.string();
  return track_from_lines(parse_timed_lines(read_file(path, kMaxTrackBytes), ',', "time", file), PhoneSet::viseme, file);
}

PhoneTrack read_track_file(const fs::path& path) {
  if (extension_is(path, ".csv")) return read_viseme_csv(path);
  if (extension_is(path, ".tsv")) return read_rhubarb_tsv(path);
  const std::string text = read_file(path, kMaxTrackBytes);
  const std::string file = path.string();
  const std::string start = trim(text.substr(0, text.find('\n')));
  const bool is_json = extension_is(path, ".json") || (!start.empty() && start.front() == '{');
  if (is_json) {
    if (text.find("\"mouthCues\"") != std::string::npos) return parse_rhubarb_json(text, file);
    return parse_pocketsphinx(text, file);
  }
  if (start.find(',') != std::string::npos)
    return track_from_lines(parse_timed_lines(text, ',', "time", file), PhoneSet::viseme, file);
  if (start.find('\t') != std::string::npos)
    return track_from_lines(parse_timed_lines(text, '\t', "", file), PhoneSet::rhubarb, file);
  refuse(file, "is not a speech track (pocketsphinx or Rhubarb JSON, Rhubarb TSV, a viseme CSV)");
}

}  // namespace facecap::lipsync
