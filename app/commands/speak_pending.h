#pragma once
// MERGE: this file goes when the lip-sync parts land together. It holds, word for word, the
// declarations `facecap speak` (speak.cpp) calls from the two lip-sync parts being written beside
// it, so that speak.cpp compiles on its own branch: the viseme tables, track readers,
// coarticulation and expression curves (lipsync/viseme_map.h, track_files.h, coarticulation.h,
// expression_curve.h) and espeak-ng and pocketsphinx (lipsync/speech_synthesis.h,
// speech_alignment.h). At the merge speak.cpp includes those headers instead, moves into
// facecap_cli (app/CMakeLists.txt) and is registered in cli.h / cli.cpp (add_speak_command).

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "../cli.h"
#include "facecap/lipsync/audio.h"
#include "facecap/lipsync/phone_track.h"
#include "facecap/lipsync/viseme_track.h"

namespace facecap::lipsync {

// viseme_map.h
VisemeTrack to_visemes(const PhoneTrack& track, VisemeSet set);
struct VisemeFallback {
  std::map<std::string, std::string> replaced;
  std::string report() const;
};
VisemeTrack fall_back_to_model(const VisemeTrack& track, const std::vector<std::string>& model_targets, VisemeFallback* out);

// track_files.h
PhoneTrack read_track_file(const std::filesystem::path& path);

// coarticulation.h
struct CoarticulationOptions {
  bool IsValid(std::string* error) const;
};
WeightTrack viseme_weights(const VisemeTrack& track, const std::vector<std::string>& model_targets, double fps,
                           const CoarticulationOptions& options = {});

// expression_curve.h
struct ExpressionCurve {
  std::string target;
  std::vector<std::pair<double, double>> points;
  double at(double t) const;
};
ExpressionCurve parse_expression_curve(const std::string& text, const std::string& flag);
void mix_expression(WeightTrack& track, const ExpressionCurve& curve);

// speech_synthesis.h
struct SpokenText {
  Audio audio;
  PhoneTrack phones;
};
SpokenText speak_text(const std::string& utf8_text, const std::string& language);

// speech_alignment.h
PhoneTrack align_audio(const Audio& audio, const std::optional<std::string>& transcript);

}  // namespace facecap::lipsync

namespace facecap::app {
// cli.h
void add_speak_command(CLI::App& root, Context& ctx);
}  // namespace facecap::app
