#include "facecap/lipsync/speech_synthesis.h"

#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <mutex>
#include <utility>

#include "facecap/core/error.h"
#include "facecap/lipsync/japanese_reading.h"
#include "utf8_text.h"

namespace facecap::lipsync {

namespace {

constexpr const char* kTextFlag = "--text";
constexpr const char* kLanguageFlag = "--lang";

struct PhonemeEvent {
  int audio_ms = 0;
  std::string name;
};

// What one synthesis hands to the callback. espeak-ng's library is one global synthesiser with
// one callback, so `collecting` points at the current synthesis' record while speaking_mutex()
// is held, and the callback has no other way to find it.
struct Synthesis {
  int sample_rate = 0;
  std::vector<std::int16_t> samples;
  std::vector<PhonemeEvent> phonemes;
};
Synthesis* collecting = nullptr;

std::mutex& speaking_mutex() {
  static std::mutex mutex;
  return mutex;
}

int collect(short* wav, int count, espeak_EVENT* events) {
  if (wav && count > 0) collecting->samples.insert(collecting->samples.end(), wav, wav + count);
  for (; events && events->type != espeakEVENT_LIST_TERMINATED; ++events)
    if (events->type == espeakEVENT_PHONEME)
      collecting->phonemes.push_back(
          {events->audio_position, std::string(events->id.string, strnlen(events->id.string, sizeof events->id.string))});
  return 0;  // go on speaking
}

// Starts espeak-ng once per process, in synchronous mode with phoneme events; its sample rate.
int espeak_sample_rate() {
  static const int rate = [] {
    const int r = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                                    espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
    if (r <= 0) throw Error(ErrorKind::file_not_found, "espeak-ng", "cannot load its data (install espeak-ng-data: scripts/setup.sh)");
    espeak_SetSynthCallback(collect);
    return r;
  }();
  return rate;
}

const char* voice_for(const std::string& language) {
  if (language == "en") return "en-us";
  if (language == "ja") return "ja";
  throw Error(ErrorKind::usage, kLanguageFlag, "'" + language + "' is not a language facecap speaks (en or ja)");
}

// espeak-ng's pauses ("_", "_:", "_!", ...) all become "_"; "_j" and the like are phonemes.
std::string unit_label(const std::string& phoneme) {
  const bool pause = !phoneme.empty() && phoneme[0] == '_' &&
                     std::none_of(phoneme.begin() + 1, phoneme.end(), [](char c) { return std::isalpha(static_cast<unsigned char>(c)); });
  return pause ? "_" : phoneme;
}

bool is_language_switch(const std::string& phoneme) { return phoneme.size() > 2 && phoneme.front() == '(' && phoneme.back() == ')'; }

// Units from phoneme events: each lasts until the next event, the last until the end of the audio,
// and a pause covers the audio before the first; empty units go, and neighbouring pauses merge.
std::vector<TimedUnit> units_of(const std::vector<PhonemeEvent>& phonemes, double duration_s) {
  std::vector<PhonemeEvent> events = {{0, "_"}};
  events.insert(events.end(), phonemes.begin(), phonemes.end());
  std::vector<TimedUnit> units;
  for (std::size_t i = 0; i < events.size(); ++i) {
    const double start = std::min(events[i].audio_ms / 1000.0, duration_s);
    const double end = i + 1 < events.size() ? std::min(events[i + 1].audio_ms / 1000.0, duration_s) : duration_s;
    const std::string label = unit_label(events[i].name);
    if (end <= start) continue;
    if (!units.empty() && units.back().label == "_" && label == "_") {
      units.back().end_s = end;
      continue;
    }
    units.push_back({start, end, label, int(units.size()) + 1});
  }
  return units;
}

void check_one_language(const std::vector<PhonemeEvent>& events) {
  for (const PhonemeEvent& e : events)
    if (is_language_switch(e.name))
      throw Error(ErrorKind::malformed, kTextFlag,
                  "espeak-ng speaks part of it with another voice " + e.name + "; write it in the language's own script");
}

Synthesis synthesise(const std::string& text, const char* voice) {
  const std::lock_guard lock(speaking_mutex());
  Synthesis synthesis;
  synthesis.sample_rate = espeak_sample_rate();
  if (espeak_SetVoiceByName(voice) != EE_OK)
    throw Error(ErrorKind::file_not_found, "espeak-ng", std::string("has no voice '") + voice + "' (install espeak-ng-data)");
  collecting = &synthesis;
  const espeak_ERROR status = espeak_Synth(text.c_str(), text.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, nullptr, nullptr);
  collecting = nullptr;
  if (status != EE_OK) throw Error(ErrorKind::internal, "espeak-ng", "could not speak the text (status " + std::to_string(status) + ")");
  return synthesis;
}

}  // namespace

SpokenText speak_text(const std::string& utf8_text, const std::string& language) {
  const char* voice = voice_for(language);
  if (std::all_of(utf8_text.begin(), utf8_text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); }))
    throw Error(ErrorKind::malformed, kTextFlag, "the text is empty");
  std::size_t bad_byte = 0;
  if (!decode_utf8(utf8_text, &bad_byte))
    throw Error(ErrorKind::malformed, kTextFlag, "is not UTF-8 text (byte " + std::to_string(bad_byte) + ")");
  const std::string spoken = language == "ja" ? japanese_reading(utf8_text, kTextFlag) : utf8_text;
  Synthesis synthesis = synthesise(spoken, voice);
  check_one_language(synthesis.phonemes);

  SpokenText out;
  out.audio = {synthesis.sample_rate, std::move(synthesis.samples)};
  out.phones.set = PhoneSet::espeak;
  out.phones.language = language;
  out.phones.source = "espeak-ng";
  out.phones.duration_s = out.audio.duration_s();
  out.phones.units = units_of(synthesis.phonemes, out.phones.duration_s);
  if (std::all_of(out.phones.units.begin(), out.phones.units.end(), [](const TimedUnit& u) { return u.label == "_"; }))
    throw Error(ErrorKind::malformed, kTextFlag, "holds nothing espeak-ng can speak");
  validate_track(out.phones);
  return out;
}

}  // namespace facecap::lipsync
