#include "facecap/lipsync/speech_alignment.h"

#include <algorithm>

#include "facecap/core/error.h"
#include "facecap/lipsync/resample.h"
#include "pocketsphinx_decoder.h"
#include "transcript_grammar.h"

namespace facecap::lipsync {

namespace {

constexpr const char* kAudioFlag = "--audio";
constexpr const char* kTranscriptFlag = "--transcript";
constexpr const char* kSilence = "SIL";

// A decoded word as an ARPAbet unit label: the phone it stands for; "SIL" for fillers (silence,
// breath, noise, the utterance's start and end).
std::string label_of(const std::string& word) {
  if (const std::string phone = phone_of_word(word); !phone.empty()) return phone;
  const auto& phones = arpabet_phones();
  return std::find(phones.begin(), phones.end(), word) != phones.end() ? word : kSilence;
}

void append_unit(std::vector<TimedUnit>& units, double start, double end, const std::string& label) {
  if (end <= start) return;
  if (!units.empty() && units.back().label == kSilence && label == kSilence) {
    units.back().end_s = end;
    return;
  }
  units.push_back({start, end, label, int(units.size()) + 1});
}

// Segments as units covering the whole audio: gaps between segments and the ends are silence.
std::vector<TimedUnit> units_of(const std::vector<DecodedSegment>& segments, double duration_s) {
  std::vector<TimedUnit> units;
  double covered = 0;
  for (const DecodedSegment& s : segments) {
    const double start = std::min(s.first_frame / kFramesPerSecond, duration_s);
    const double end = std::min((s.last_frame + 1) / kFramesPerSecond, duration_s);
    append_unit(units, covered, start, kSilence);
    append_unit(units, std::max(start, covered), end, label_of(s.word));
    covered = std::max(covered, end);
  }
  append_unit(units, covered, duration_s, kSilence);
  return units;
}

// The fewest phones the transcript can be spoken with: a path that stops short of the grammar's
// end (pocketsphinx then reports the best partial path) has fewer.
std::size_t fewest_phones(const std::vector<WordPronunciations>& words) {
  std::size_t fewest = 0;
  for (const WordPronunciations& word : words) {
    std::size_t shortest = 1;  // a word cmudict lacks is one phone or more
    if (!word.empty())
      shortest = std::min_element(word.begin(), word.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); })->size();
    fewest += shortest;
  }
  return fewest;
}

std::vector<DecodedSegment> aligned_to_transcript(const Audio& speech, const std::string& transcript) {
  const std::vector<std::string> words = transcript_words(transcript);
  if (words.empty()) throw Error(ErrorKind::malformed, kTranscriptFlag, "the transcript has no words");
  PocketsphinxDecoder decoder(PocketsphinxDecoder::Search::grammar);
  for (const std::string& phone : arpabet_phones()) decoder.add_word(phone_word(phone), phone);
  std::vector<WordPronunciations> pronunciations;
  for (const std::string& word : words) pronunciations.push_back(decoder.pronunciations(word));
  const auto segments = decoder.decode(speech.samples, phone_grammar(pronunciations));
  const auto phone_count = segments ? std::count_if(segments->begin(), segments->end(),
                                                    [](const DecodedSegment& s) { return !phone_of_word(s.word).empty(); })
                                    : 0;
  if (std::size_t(phone_count) < fewest_phones(pronunciations))
    throw Error(ErrorKind::malformed, kTranscriptFlag, "pocketsphinx cannot align it with the audio: is it what is spoken?");
  return *segments;
}

std::vector<DecodedSegment> phone_loop(const Audio& speech) {
  PocketsphinxDecoder decoder(PocketsphinxDecoder::Search::phone_loop);
  return decoder.decode(speech.samples).value_or(std::vector<DecodedSegment>{});
}

}  // namespace

PhoneTrack align_audio(const Audio& audio, const std::optional<std::string>& transcript) {
  if (audio.sample_rate <= 0 || audio.samples.empty())
    throw Error(ErrorKind::malformed, kAudioFlag, "holds no audio (no samples, or no sample rate)");
  const Audio speech = resample(audio, kModelSampleRate);
  PhoneTrack track;
  track.set = PhoneSet::arpabet;
  track.language = "en";
  track.source = "pocketsphinx";
  track.duration_s = audio.duration_s();
  track.units = units_of(transcript ? aligned_to_transcript(speech, *transcript) : phone_loop(speech), track.duration_s);
  validate_track(track);
  return track;
}

}  // namespace facecap::lipsync
