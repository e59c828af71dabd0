// How well pocketsphinx finds the lip closures of real speech (speech_alignment.h): the five
// LibriVox clips of ../shared/data/phoneme/pocketsphinx-librivox-align, against the phone
// alignment given with them (pocketsphinx 5's aligner, same acoustic model). A lip closure is a
// P, B or M phone (all three are the viseme PP); a closure of the given alignment is found when
// the aligned track has a P, B or M whose middle lies within 80 ms of its middle (docs/accuracy.md,
// "Speech alignment"). The audio is read as the speak command reads it, the given alignment only to grade.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "facecap/core/file_io.h"
#include "facecap/lipsync/audio.h"
#include "facecap/lipsync/speech_alignment.h"
#include "test_support.h"

namespace facecap::lipsync {
namespace {

const std::string kClips = "phoneme/pocketsphinx-librivox-align";
const std::vector<std::string> kClipNames = {"0870", "0880", "0890", "0920", "0930"};
constexpr double kClosureTolerance_s = 0.080;

std::filesystem::path clip_file(const std::string& name, const std::string& extension) {
  return test::shared_data() / kClips / ("sense_and_sensibility_01_austen_64kb-" + name + extension);
}

bool is_closure(const std::string& phone) { return phone == "P" || phone == "B" || phone == "M"; }

// The middles of the closures of the given alignment's phones (words' "w" children: b begin, d duration).
std::vector<double> given_closures(const std::string& name) {
  const auto json = nlohmann::json::parse(read_file(clip_file(name, ".phone.json")));
  std::vector<double> middles;
  for (const auto& word : json.at("w"))
    for (const auto& phone : word.value("w", nlohmann::json::array()))
      if (is_closure(phone.at("t").get<std::string>()))
        middles.push_back(phone.at("b").get<double>() + phone.at("d").get<double>() / 2);
  return middles;
}

std::vector<double> found_closures(const PhoneTrack& track) {
  std::vector<double> middles;
  for (const TimedUnit& u : track.units)
    if (is_closure(u.label)) middles.push_back((u.start_s + u.end_s) / 2);
  return middles;
}

// How many of `wanted` have one of `candidates` within the tolerance.
int matched(const std::vector<double>& wanted, const std::vector<double>& candidates) {
  int count = 0;
  for (double w : wanted)
    count += std::any_of(candidates.begin(), candidates.end(), [&](double c) { return std::abs(c - w) <= kClosureTolerance_s; });
  return count;
}

struct ClosureScore {
  int given = 0, found_given = 0;  // recall: the given closures the track has
  int found = 0, found_true = 0;   // precision: the track's closures the given alignment has
  double recall() const { return given ? double(found_given) / given : 0; }
  double precision() const { return found ? double(found_true) / found : 0; }
};

ClosureScore score_all_clips(bool with_transcript) {
  ClosureScore score;
  double audio_s = 0;
  const auto started = std::chrono::steady_clock::now();
  for (const std::string& name : kClipNames) {
    const Audio audio = read_wav(clip_file(name, ".wav"));
    std::optional<std::string> transcript;
    if (with_transcript) transcript = read_file(clip_file(name, ".txt"));
    const PhoneTrack track = align_audio(audio, transcript);
    const auto given = given_closures(name), found = found_closures(track);
    std::printf("clip %s: %zu given closures, %d found; %zu found closures, %d given\n", name.c_str(), given.size(),
                matched(given, found), found.size(), matched(found, given));
    score.given += int(given.size());
    score.found_given += matched(given, found);
    score.found += int(found.size());
    score.found_true += matched(found, given);
    audio_s += audio.duration_s();
  }
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::printf("%s: closures within 80 ms %d/%d = %.0f %% (precision %d/%d = %.0f %%); %.1f s of audio in %.1f s\n",
              with_transcript ? "with the transcript" : "from the audio alone", score.found_given, score.given,
              100 * score.recall(), score.found_true, score.found, 100 * score.precision(), audio_s, took_s);
  return score;
}

TEST(SpeechAlignmentAccuracy, WithTheTranscriptTheLipClosuresAreWhereTheGivenAlignmentHasThem) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(kClips);
  const ClosureScore score = score_all_clips(true);
  ASSERT_GT(score.given, 20);  // the five clips hold some thirty closures
  // The target is 80 % of the closures (docs/accuracy.md); measured 29/29, and no closure where the
  // given alignment has none (29/29).
  EXPECT_GE(score.recall(), 0.80);
  EXPECT_GE(score.precision(), 0.90);
}

TEST(SpeechAlignmentAccuracy, FromTheAudioAloneMostLipClosuresAreFound) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(kClips);
  const ClosureScore score = score_all_clips(false);
  ASSERT_GT(score.given, 20);
  // The target is 80 % of the closures (docs/accuracy.md); measured 28/29 (97 %), with 29 of its 33
  // closures (88 %) where the given alignment has one: the phone loop hears a few B/P/M that are not
  // there, which close the lips where they stay open.
  EXPECT_GE(score.recall(), 0.80);
  EXPECT_GE(score.precision(), 0.80);
}

}  // namespace
}  // namespace facecap::lipsync
