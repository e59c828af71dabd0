#include "facecap/lipsync/viseme_map.h"

#include <algorithm>
#include <cctype>
#include <optional>
#include <span>

#include "facecap/core/error.h"

namespace facecap::lipsync {
namespace {

// A unit's mouth in OVR visemes; a diphthong glides into a second one.
struct UnitShape {
  std::string_view label;
  std::string_view viseme;
  std::string_view glide = {};
};

// Where a diphthong's glide starts, as a share of the unit: its first vowel is the longer part.
constexpr double kGlideStart = 0.6;

// CMU ARPAbet (cmudict.phones), without stress digits. HH and NG have no lip shape of their own:
// kk is the mid-open shape that the neighbouring vowels, far more dominant, pull into theirs.
constexpr UnitShape kArpabet[] = {
    {"AA", "viseme_aa"}, {"AE", "viseme_aa"}, {"AH", "viseme_aa"}, {"AO", "viseme_oh"},
    {"AW", "viseme_aa", "viseme_ou"}, {"AY", "viseme_aa", "viseme_ih"}, {"B", "viseme_PP"},
    {"CH", "viseme_CH"}, {"D", "viseme_DD"}, {"DH", "viseme_TH"}, {"EH", "viseme_E"},
    {"ER", "viseme_RR"}, {"EY", "viseme_E", "viseme_ih"}, {"F", "viseme_FF"}, {"G", "viseme_kk"},
    {"HH", "viseme_kk"}, {"IH", "viseme_ih"}, {"IY", "viseme_ih"}, {"JH", "viseme_CH"},
    {"K", "viseme_kk"}, {"L", "viseme_nn"}, {"M", "viseme_PP"}, {"N", "viseme_nn"},
    {"NG", "viseme_kk"}, {"OW", "viseme_oh", "viseme_ou"}, {"OY", "viseme_oh", "viseme_ih"},
    {"P", "viseme_PP"}, {"R", "viseme_RR"}, {"S", "viseme_SS"}, {"SH", "viseme_CH"},
    {"T", "viseme_DD"}, {"TH", "viseme_TH"}, {"UH", "viseme_ou"}, {"UW", "viseme_ou"},
    {"V", "viseme_FF"}, {"W", "viseme_ou"}, {"Y", "viseme_ih"}, {"Z", "viseme_SS"},
    {"ZH", "viseme_CH"},
};

// espeak-ng's English mnemonics (its phoneme tables' names, as its phoneme events give them);
// variants such as "t#", "l/2", "r-", "I2" are read as their base phoneme (espeak_shape).
constexpr UnitShape kEspeakEnglish[] = {
    {"p", "viseme_PP"}, {"b", "viseme_PP"}, {"m", "viseme_PP"}, {"f", "viseme_FF"},
    {"v", "viseme_FF"}, {"T", "viseme_TH"}, {"D", "viseme_TH"}, {"t", "viseme_DD"},
    {"d", "viseme_DD"}, {"k", "viseme_kk"}, {"g", "viseme_kk"}, {"x", "viseme_kk"},
    {"N", "viseme_kk"}, {"h", "viseme_kk"}, {"?", "viseme_kk"}, {"tS", "viseme_CH"},
    {"dZ", "viseme_CH"}, {"S", "viseme_CH"}, {"Z", "viseme_CH"}, {"s", "viseme_SS"},
    {"z", "viseme_SS"}, {"n", "viseme_nn"}, {"l", "viseme_nn"}, {"r", "viseme_RR"},
    {"w", "viseme_ou"}, {"j", "viseme_ih"}, {";", "viseme_ih"},  // ';' the glide it adds after [i] before a vowel
    {"a", "viseme_aa"}, {"a#", "viseme_aa"}, {"aa", "viseme_aa"}, {"A:", "viseme_aa"},
    {"A@", "viseme_aa"}, {"A~", "viseme_aa"}, {"V", "viseme_aa"}, {"@", "viseme_E"},
    {"@L", "viseme_E", "viseme_nn"}, {"3", "viseme_RR"}, {"3:", "viseme_RR"}, {"IR", "viseme_RR"},
    {"VR", "viseme_RR"}, {"e", "viseme_E"}, {"E", "viseme_E"}, {"e@", "viseme_E"},
    {"eI", "viseme_E", "viseme_ih"}, {"I", "viseme_ih"}, {"i", "viseme_ih"},
    {"i@", "viseme_ih", "viseme_E"}, {"0", "viseme_oh"}, {"O", "viseme_oh"}, {"O@", "viseme_oh"},
    {"o", "viseme_oh"}, {"o@", "viseme_oh"}, {"O~", "viseme_oh"}, {"OI", "viseme_oh", "viseme_ih"},
    {"oU", "viseme_oh", "viseme_ou"}, {"aU", "viseme_aa", "viseme_ou"},
    {"aU@", "viseme_aa", "viseme_ou"}, {"aI", "viseme_aa", "viseme_ih"}, {"aI@", "viseme_aa", "viseme_ih"},
    {"U", "viseme_ou"}, {"u:", "viseme_ou"}, {"U@", "viseme_ou", "viseme_E"},
};

// espeak-ng's Japanese mnemonics: the five vowels, the moraic nasal in its forms (N, N\, and a
// nasal vowel before a fricative), the consonants in X-SAMPA ("s\" し, "t_s\" ち, "p\" ふ, "C"
// ひ, "r`" the flap, "_j" the palatal glide of きゃ).
constexpr UnitShape kEspeakJapanese[] = {
    {"a", "viseme_aa"}, {"i", "viseme_ih"}, {"u", "viseme_ou"}, {"e", "viseme_E"},
    {"o", "viseme_oh"}, {"N", "viseme_nn"}, {"N\\", "viseme_nn"}, {"n", "viseme_nn"},
    {"J", "viseme_nn"}, {"a~", "viseme_nn"}, {"i~", "viseme_nn"}, {"u~", "viseme_nn"},
    {"e~", "viseme_nn"}, {"o~", "viseme_nn"}, {"m", "viseme_PP"}, {"p", "viseme_PP"},
    {"b", "viseme_PP"}, {"p\\", "viseme_ou"}, {"F", "viseme_ou"}, {"v", "viseme_FF"},
    {"k", "viseme_kk"}, {"g", "viseme_kk"}, {"h", "viseme_kk"}, {"C", "viseme_kk"},
    {"?", "viseme_kk"}, {"s", "viseme_SS"}, {"z", "viseme_SS"}, {"t_s", "viseme_SS"},
    {"d_z", "viseme_SS"}, {"s\\", "viseme_CH"}, {"z\\", "viseme_CH"}, {"t_s\\", "viseme_CH"},
    {"d_z\\", "viseme_CH"}, {"tS", "viseme_CH"}, {"dZ", "viseme_CH"}, {"S", "viseme_CH"},
    {"t", "viseme_DD"}, {"d", "viseme_DD"}, {"r`", "viseme_DD"}, {"r", "viseme_DD"},
    {"j", "viseme_ih"}, {"_j", "viseme_ih"}, {"w", "viseme_ou"},
};

// Rhubarb Lip Sync's shapes, by its own descriptions: A closed (P B M), B clenched teeth (most
// consonants), C open (EH, AE), D wide open (AA), E slightly rounded (AO, ER), F puckered (UW,
// OW, W), G upper teeth on the lower lip (F V), H tongue up (long L), X at rest.
constexpr UnitShape kRhubarb[] = {
    {"A", "viseme_PP"}, {"B", "viseme_SS"}, {"C", "viseme_E"}, {"D", "viseme_aa"}, {"E", "viseme_oh"},
    {"F", "viseme_ou"}, {"G", "viseme_FF"}, {"H", "viseme_nn"}, {"X", "viseme_sil"},
};

constexpr UnitShape kSilence{"", "viseme_sil"};

std::optional<UnitShape> find_in(std::span<const UnitShape> table, std::string_view label) {
  for (const UnitShape& s : table)
    if (s.label == label) return s;
  return std::nullopt;
}

// Upper case without a stress digit; silences and pocketsphinx's fillers ("+NSN+") are silence.
std::optional<UnitShape> arpabet_shape(std::string label) {
  for (char& c : label) c = char(std::toupper(static_cast<unsigned char>(c)));
  if (label == "SIL" || label == "SP" || label == "<SIL>" || (label.size() > 2 && label.front() == '+' && label.back() == '+'))
    return kSilence;
  // An unstressed AH is the schwa, a mid-open mouth, not the open vowel of 'cut'.
  if (label == "AH0") return UnitShape{"AH0", "viseme_E"};
  if (label.size() > 1 && label.back() >= '0' && label.back() <= '2') label.pop_back();
  return find_in(kArpabet, label);
}

// espeak-ng marks variants of a phoneme with a trailing '#', '/', '-', ';', ':' or digit
// ("t#", "l/2", "r-", "@5", "i@3", a long "a:"): read the label, then its shorter forms.
std::optional<UnitShape> espeak_shape(std::string_view label, std::span<const UnitShape> table) {
  while (!label.empty() && (label.front() == '\'' || label.front() == ',' || label.front() == '%' || label.front() == '='))
    label.remove_prefix(1);  // stress marks
  if (auto s = find_in(table, label)) return s;
  if (!label.empty() && label.front() == '_') return kSilence;  // pauses: "_", "_:", "_!"
  constexpr std::string_view kVariantMarks = "#/-;:0123456789";
  while (label.size() > 1 && kVariantMarks.find(label.back()) != std::string_view::npos) {
    label.remove_suffix(1);
    if (auto s = find_in(table, label)) return s;
  }
  return std::nullopt;
}

bool is_language_switch(std::string_view label) {
  return label.size() > 2 && label.front() == '(' && label.back() == ')';
}

std::span<const UnitShape> espeak_table(std::string_view language) {
  if (language == "ja") return kEspeakJapanese;
  return kEspeakEnglish;
}

std::optional<UnitShape> shape_of(PhoneSet set, std::string_view language, const std::string& label) {
  switch (set) {
    case PhoneSet::arpabet: return arpabet_shape(label);
    case PhoneSet::espeak: return espeak_shape(label, espeak_table(language));
    case PhoneSet::rhubarb: return find_in(kRhubarb, label);
    case PhoneSet::viseme: break;
  }
  if (!is_viseme_name(label)) return std::nullopt;
  return UnitShape{label, label};
}

std::string what_labels_are(PhoneSet set, std::string_view language) {
  switch (set) {
    case PhoneSet::arpabet: return "an ARPAbet phone (cmudict's 39 phones, stress digits allowed, SIL, +FILLER+)";
    case PhoneSet::espeak: return language == "ja" ? "an espeak-ng Japanese phoneme" : "an espeak-ng English phoneme";
    case PhoneSet::rhubarb: return "a Rhubarb Lip Sync mouth shape (A-H, X)";
    case PhoneSet::viseme: break;
  }
  return "a viseme name (viseme_sil ... viseme_ou, viseme_a ... viseme_N, neutral)";
}

// `viseme` in `set`: itself when the set has it (or it is the neutral), else the nearest.
std::string in_set(std::string_view viseme, const std::vector<std::string>& set_names) {
  if (viseme == kRestViseme) return std::string(viseme);
  return nearest_viseme(viseme, set_names);
}

void add_keys(const UnitShape& shape, const TimedUnit& unit, const std::vector<std::string>& set_names, VisemeTrack* out) {
  const double glide_at = unit.start_s + kGlideStart * (unit.end_s - unit.start_s);
  const bool glides = !shape.glide.empty();
  out->keys.push_back({unit.start_s, glides ? glide_at : unit.end_s, in_set(shape.viseme, set_names), unit.label, unit.position});
  if (glides) out->keys.push_back({glide_at, unit.end_s, in_set(shape.glide, set_names), unit.label, unit.position});
}

}  // namespace

VisemeTrack to_visemes(const PhoneTrack& track, VisemeSet set) {
  validate_track(track);
  if (track.set == PhoneSet::espeak && track.language != "en" && track.language != "ja")
    throw Error(ErrorKind::malformed, track.source, "language '" + track.language + "' has no espeak-ng viseme table (en, ja)");
  const std::vector<std::string> set_names = viseme_names(set);
  VisemeTrack out{set, {}, track.duration_s};
  std::string language = track.language;
  for (const TimedUnit& unit : track.units) {
    if (track.set == PhoneSet::espeak && is_language_switch(unit.label)) {
      // espeak-ng spells every language in one ASCII alphabet; a switch to another language than
      // Japanese is read with the English table, which knows most of its letters.
      language = unit.label.substr(1, unit.label.size() - 2);
      continue;
    }
    const std::optional<UnitShape> shape = shape_of(track.set, language, unit.label);
    if (!shape)
      throw Error(ErrorKind::malformed, track.source,
                  "unit " + std::to_string(unit.position) + " ('" + unit.label + "') is not " +
                      what_labels_are(track.set, language));
    add_keys(*shape, unit, set_names, &out);
  }
  return out;
}

}  // namespace facecap::lipsync
