#include "facecap/lipsync/coarticulation.h"

#include <algorithm>
#include <cmath>

#include "facecap/core/error.h"
#include "facecap/lipsync/viseme_fallback.h"

namespace facecap::lipsync {
namespace {

bool positive(double v) { return std::isfinite(v) && v > 0; }

bool is_vowel(std::string_view v) {
  for (std::string_view name : {"viseme_aa", "viseme_E", "viseme_ih", "viseme_oh", "viseme_ou", "viseme_a", "viseme_i",
                                "viseme_u", "viseme_e", "viseme_o"})
    if (v == name) return true;
  return false;
}

// One key as the model sees it: where it is, how strongly and how far it pulls, and which
// target it pulls (-1: the neutral).
struct Segment {
  double start_s, end_s;
  double alpha, before_s, after_s;
  int target;
  double dominance(double t, double exponent) const {
    if (t < start_s) return alpha * std::exp(-std::pow((start_s - t) / before_s, exponent));
    if (t > end_s) return alpha * std::exp(-std::pow((t - end_s) / after_s, exponent));
    return alpha;
  }
};

Segment segment_of(const VisemeKey& key, int target, const CoarticulationOptions& o) {
  Segment s{key.start_s, key.end_s, o.consonant_dominance, o.anticipation_s, o.carryover_s, target};
  if (key.viseme == "viseme_PP" || key.viseme == "viseme_FF") {
    s.alpha = key.viseme == "viseme_PP" ? o.lip_closure_dominance : o.lip_teeth_dominance;
    s.before_s = s.after_s = o.lip_contact_reach_s;
  } else if (is_vowel(key.viseme)) {
    s.alpha = o.vowel_dominance;
  } else if (key.viseme == "viseme_sil" || key.viseme == kRestViseme) {
    s.alpha = o.silence_dominance;
  }
  return s;
}

int target_index(const VisemeKey& key, const std::vector<std::string>& targets) {
  if (key.viseme == kRestViseme) return -1;
  const auto it = std::find(targets.begin(), targets.end(), key.viseme);
  if (it == targets.end())
    throw Error(ErrorKind::inconsistent, "viseme track",
                "key " + std::to_string(key.position) + " shows " + key.viseme +
                    ", which is not a target of the model (fall back to the visemes it has first)");
  return int(it - targets.begin());
}

}  // namespace

bool CoarticulationOptions::IsValid(std::string* error) const {
  std::string why;
  for (double v : {vowel_dominance, consonant_dominance, lip_closure_dominance, lip_teeth_dominance, silence_dominance})
    if (!positive(v)) why = "every dominance must be a positive number";
  for (double v : {anticipation_s, carryover_s, lip_contact_reach_s})
    if (!positive(v)) why = "the reaches before and after a segment must be positive numbers of seconds";
  if (!(exponent >= 0.5 && exponent <= 4)) why = "the exponent must be 0.5..4";
  if (!positive(rest_dominance) || rest_dominance > 1) why = "the rest dominance must be in (0, 1]";
  if (error) *error = why;
  return why.empty();
}

WeightTrack viseme_weights(const VisemeTrack& track, const std::vector<std::string>& model_targets, double fps,
                           const CoarticulationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw Error(ErrorKind::usage, "coarticulation options", why);
  if (!(fps >= 1 && fps <= 1000)) throw Error(ErrorKind::usage, "frame rate", "must be 1..1000 frames per second");
  std::vector<Segment> segments;
  double duration = std::max(track.duration_s, 0.0);
  for (const VisemeKey& key : track.keys) {
    segments.push_back(segment_of(key, target_index(key, model_targets), options));
    duration = std::max(duration, key.end_s);
  }
  WeightTrack out;
  out.fps = fps;
  out.targets = model_targets;
  out.duration_s = duration;
  const int frames = std::max(1, int(std::ceil(duration * fps - 1e-9)));
  std::vector<double> pull(model_targets.size());
  out.frames.reserve(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / fps;
    std::fill(pull.begin(), pull.end(), 0.0);
    double total = options.rest_dominance;
    for (const Segment& s : segments) {
      const double d = s.dominance(t, options.exponent);
      total += d;
      if (s.target >= 0) pull[s.target] += d;
    }
    std::vector<float>& weights = out.frames.emplace_back(model_targets.size());
    for (std::size_t k = 0; k < pull.size(); ++k) weights[k] = float(std::clamp(pull[k] / total, 0.0, 1.0));
  }
  return out;
}

}  // namespace facecap::lipsync
