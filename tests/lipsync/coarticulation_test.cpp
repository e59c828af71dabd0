// Coarticulation (coarticulation.h): the dominance model's weights on made tracks and on the real
// alignments of ../shared/data/phoneme/pocketsphinx-librivox-align.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "alignment_clips.h"
#include "facecap/core/error.h"
#include "facecap/lipsync/coarticulation.h"
#include "facecap/lipsync/track_files.h"
#include "facecap/lipsync/viseme_map.h"
#include "test_support.h"

namespace facecap::lipsync {
namespace {

const std::vector<std::string> kOvr = viseme_names(VisemeSet::ovr15);

int index_of(const WeightTrack& w, const std::string& target) {
  return int(std::find(w.targets.begin(), w.targets.end(), target) - w.targets.begin());
}

VisemeTrack keys_of(std::vector<VisemeKey> keys, double duration) { return {VisemeSet::ovr15, std::move(keys), duration}; }

// "apa" with a P of `p_s` seconds between two 0.15 s vowels, silence around; the P starts at
// 0.35 s + `shift_s`.
VisemeTrack apa(double p_s, double shift_s = 0) {
  const double a = 0.2 + shift_s, p = a + 0.15, b = p + p_s;
  return keys_of({{0, a, "viseme_sil", "", 0},
                  {a, p, "viseme_aa", "", 0},
                  {p, b, "viseme_PP", "", 0},
                  {b, b + 0.15, "viseme_aa", "", 0},
                  {b + 0.15, b + 0.35, "viseme_sil", "", 0}},
                 b + 0.35);
}

TEST(Coarticulation, FramesCoverTheTrackAndWeightsStayInRange) {
  const WeightTrack w = viseme_weights(apa(0.05), kOvr, 30);
  EXPECT_EQ(w.targets, kOvr);
  EXPECT_DOUBLE_EQ(w.duration_s, 0.35 + 0.05 + 0.35);
  EXPECT_EQ(w.frame_count(), int(std::ceil(w.duration_s * 30)));
  for (const std::vector<float>& frame : w.frames) {
    ASSERT_EQ(frame.size(), kOvr.size());
    double sum = 0;
    for (float x : frame) {
      EXPECT_GE(x, 0.0f);
      sum += x;
    }
    EXPECT_LE(sum, 1.0 + 1e-6);
  }
  // A track of no length still has a frame; at 24 fps 1 s is 24 frames.
  EXPECT_EQ(viseme_weights(keys_of({}, 0), kOvr, 30).frame_count(), 1);
  EXPECT_EQ(viseme_weights(keys_of({{0, 1, "viseme_aa", "", 0}}, 1), kOvr, 24).frame_count(), 24);
}

// A step from one viseme to the next would move some weight by up to 1 between two samples
// however finely they are taken; the dominance functions are continuous, so at 1000 samples a
// second no weight moves by more than a few hundredths from one millisecond to the next.
TEST(Coarticulation, NoPoppingBetweenVisemes) {
  const WeightTrack w = viseme_weights(apa(0.04), kOvr, 1000);
  double largest_step = 0;
  for (int f = 1; f < w.frame_count(); ++f)
    for (std::size_t k = 0; k < kOvr.size(); ++k)
      largest_step = std::max(largest_step, std::abs(double(w.frames[f][k]) - double(w.frames[f - 1][k])));
  EXPECT_LT(largest_step, 0.1) << "a weight jumps between two milliseconds";
  EXPECT_GT(largest_step, 0.0);
}

// Short P, B and M still close the lips: the PP weight reaches 0.8 within the phone widened by a
// frame, down to P's of 30 ms (pocketsphinx's shortest phone, three 10 ms frames) at 24, 30 and
// 60 fps wherever the P falls between two frames, while the vowels around still open.
TEST(Coarticulation, ShortClosuresStillCloseTheLips) {
  for (double p_s : {0.03, 0.04, 0.08})
    for (double fps : {24.0, 30.0, 60.0})
      for (double frames_late : {0.0, 0.25, 0.5, 0.75}) {
        const double p = 0.35 + frames_late / fps;
        const WeightTrack w = viseme_weights(apa(p_s, frames_late / fps), kOvr, fps);
        EXPECT_GE(test::peak_weight(w, "viseme_PP", p - 1 / fps, p + p_s + 1 / fps), 0.8f)
            << "P of " << p_s << " s at " << fps << " fps, " << frames_late << " frames late";
        // The middle of the first vowel, 75 ms before the P, is still mostly open.
        EXPECT_GT(w.frames[std::size_t(std::lround((p - 0.075) * fps))][std::size_t(index_of(w, "viseme_aa"))], 0.5f);
      }
}

TEST(Coarticulation, LongSegmentsHoldTheirShapeAndTheFaceRestsFarFromSpeech) {
  const WeightTrack w = viseme_weights(keys_of({{1.0, 1.5, "viseme_oh", "", 0}}, 3.0), kOvr, 30);
  EXPECT_GT(w.frames[37][index_of(w, "viseme_oh")], 0.99f);  // 1.23 s, inside
  EXPECT_LT(w.frames[0][index_of(w, "viseme_oh")], 0.01f);   // a second before it
  EXPECT_LT(w.frames[89][index_of(w, "viseme_oh")], 0.01f);  // 1.5 s after it
  EXPECT_GT(w.frames[28][index_of(w, "viseme_oh")], 0.3f);   // anticipated 67 ms before
}

TEST(Coarticulation, TargetsOutsideTheModelAndBadOptionsAreRefused) {
  std::vector<std::string> no_pp = kOvr;
  no_pp.erase(std::find(no_pp.begin(), no_pp.end(), "viseme_PP"));
  EXPECT_EQ(test::thrown_kind([&] { viseme_weights(apa(0.05), no_pp, 30); }), ErrorKind::inconsistent);
  EXPECT_EQ(test::thrown_kind([&] { viseme_weights(apa(0.05), kOvr, 0); }), ErrorKind::usage);
  CoarticulationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.anticipation_s = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("seconds"), std::string::npos);
  EXPECT_EQ(test::thrown_kind([&] { viseme_weights(apa(0.05), kOvr, 30, o); }), ErrorKind::usage);
  o = {};
  o.exponent = 9;
  EXPECT_FALSE(o.IsValid(nullptr));
}

// The five real alignments: at every P, B and M the PP weight peaks at 0.8 or more within the
// phone widened by one frame each side (30 fps, the speak command's default; docs/accuracy.md,
// "Lip-sync: closures": the lowest peak measured is 0.889).
TEST(Coarticulation, EveryRealBilabialClosesTheLips) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(test::kAlignmentFolder);
  int closures = 0;
  float lowest_peak = 1;
  for (const std::string& id : test::kAlignmentClips) {
    const PhoneTrack phones = read_pocketsphinx_json(test::alignment_clip(id, ".phone.json"));
    const WeightTrack w = viseme_weights(to_visemes(phones, VisemeSet::ovr15), kOvr, 30);
    for (const TimedUnit& u : phones.units) {
      if (u.label != "P" && u.label != "B" && u.label != "M") continue;
      const float peak = test::peak_weight(w, "viseme_PP", u.start_s - 1 / w.fps, u.end_s + 1 / w.fps);
      EXPECT_GE(peak, 0.8f) << id << " " << u.label << " at " << u.start_s << " s";
      lowest_peak = std::min(lowest_peak, peak);
      ++closures;
    }
  }
  EXPECT_EQ(closures, 7 + 2 + 3 + 11 + 6);  // the P/B/M phones of the five alignments
  std::printf("%d P/B/M phones: the lowest PP peak is %.3f\n", closures, double(lowest_peak));
}

}  // namespace
}  // namespace facecap::lipsync
