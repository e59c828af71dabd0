#include "facecap/lipsync/viseme_fallback.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "facecap/blend/expressions.h"

namespace facecap::lipsync {
namespace {

// A mouth by three features, each 0..1: lips apart (0 pressed together, 1 the widest 'a'),
// spread sideways (1 the widest 'i'), rounded and pushed forward (1 the tightest 'u'). Placed
// from the visemes' own descriptions (blend/expressions.h) and the phonetics of the sounds they
// stand for; the Japanese five vowels sit slightly less open and less rounded than their English
// neighbours, as Japanese vowels are. Only the order of distances matters.
struct MouthShape {
  std::string_view name;
  double apart, spread, rounded;
};

constexpr std::array<MouthShape, 22> kMouths{{
    {kRestViseme, 0.10, 0.0, 0.0},  // lips lightly together, relaxed
    {"viseme_sil", 0.08, 0.0, 0.0},
    {"viseme_PP", 0.0, 0.0, 0.1},   // pressed together
    {"viseme_FF", 0.15, 0.2, 0.0},  // lower lip under the upper teeth
    {"viseme_TH", 0.25, 0.25, 0.0},
    {"viseme_DD", 0.25, 0.3, 0.0},
    {"viseme_kk", 0.35, 0.25, 0.0},
    {"viseme_CH", 0.2, 0.0, 0.6},   // lips pushed out over close teeth
    {"viseme_SS", 0.15, 0.5, 0.0},  // teeth together, lips spread
    {"viseme_nn", 0.2, 0.3, 0.0},
    {"viseme_RR", 0.25, 0.0, 0.5},
    {"viseme_aa", 1.0, 0.3, 0.0},
    {"viseme_E", 0.6, 0.5, 0.0},
    {"viseme_ih", 0.35, 0.7, 0.0},
    {"viseme_oh", 0.6, 0.0, 0.7},
    {"viseme_ou", 0.3, 0.0, 1.0},
    {"viseme_a", 0.9, 0.3, 0.0},
    {"viseme_i", 0.3, 0.7, 0.0},
    {"viseme_u", 0.3, 0.0, 0.8},
    {"viseme_e", 0.55, 0.5, 0.0},
    {"viseme_o", 0.6, 0.0, 0.6},
    {"viseme_N", 0.05, 0.1, 0.05},  // the mouth almost closed on the nasal
}};

const MouthShape* find_mouth(std::string_view name) {
  for (const MouthShape& m : kMouths)
    if (m.name == name) return &m;
  return nullptr;
}

double distance(const MouthShape& a, const MouthShape& b) {
  return std::hypot(a.apart - b.apart, a.spread - b.spread, a.rounded - b.rounded);
}

}  // namespace

std::vector<std::string> viseme_names(VisemeSet set) {
  std::vector<std::string> names;
  for (const blend::Expression& e : set == VisemeSet::ovr15 ? blend::visemes() : blend::japanese_visemes())
    names.emplace_back(e.name);
  return names;
}

bool is_viseme_name(std::string_view name) { return find_mouth(name) != nullptr; }

std::string nearest_viseme(std::string_view viseme, const std::vector<std::string>& candidates) {
  if (std::find(candidates.begin(), candidates.end(), viseme) != candidates.end()) return std::string(viseme);
  const MouthShape* from = find_mouth(viseme);
  const MouthShape* best = find_mouth(kRestViseme);
  if (!from) return std::string(best->name);
  double best_distance = distance(*from, *best);
  for (const std::string& c : candidates) {
    const MouthShape* m = find_mouth(c);
    if (m && distance(*from, *m) < best_distance) {
      best = m;
      best_distance = distance(*from, *m);
    }
  }
  return std::string(best->name);
}

VisemeSet viseme_set_for_model(const std::vector<std::string>& model_targets, const std::string& language) {
  auto share = [&](VisemeSet set) {  // of the set's visemes, the share the model has
    const std::vector<std::string> names = viseme_names(set);
    const auto has = std::count_if(names.begin(), names.end(), [&](const std::string& v) {
      return std::find(model_targets.begin(), model_targets.end(), v) != model_targets.end();
    });
    return double(has) / double(names.size());
  };
  const double ovr = share(VisemeSet::ovr15), japanese = share(VisemeSet::japanese6);
  if (ovr != japanese) return ovr > japanese ? VisemeSet::ovr15 : VisemeSet::japanese6;
  return language == "ja" ? VisemeSet::japanese6 : VisemeSet::ovr15;
}

std::string VisemeFallback::report() const {
  if (replaced.empty()) return {};
  std::string line = "the model has no ";
  for (auto it = replaced.begin(); it != replaced.end(); ++it) {
    if (it != replaced.begin()) line += ", ";
    line += it->first + " (shown as " + (it->second == kRestViseme ? "the neutral" : it->second) + ")";
  }
  return line;
}

VisemeTrack fall_back_to_model(const VisemeTrack& track, const std::vector<std::string>& model_targets,
                               VisemeFallback* out) {
  VisemeTrack result = track;
  VisemeFallback fallback;
  for (VisemeKey& key : result.keys) {
    if (key.viseme == kRestViseme ||
        std::find(model_targets.begin(), model_targets.end(), key.viseme) != model_targets.end())
      continue;
    const std::string shown = nearest_viseme(key.viseme, model_targets);
    fallback.replaced[key.viseme] = shown;
    key.viseme = shown;
  }
  if (out) *out = std::move(fallback);
  return result;
}

}  // namespace facecap::lipsync
