// The viseme tables (viseme_map.h) and the nearest-viseme fallback (viseme_fallback.h).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "facecap/core/error.h"
#include "facecap/lipsync/viseme_map.h"
#include "test_support.h"

namespace facecap::lipsync {
namespace {

// A track of back-to-back units of 0.1 s, each at its position (1, 2, ...).
PhoneTrack track_of(PhoneSet set, const std::vector<std::string>& labels, const std::string& language = "en") {
  PhoneTrack t;
  t.set = set;
  t.language = language;
  t.source = "test track";
  for (std::size_t i = 0; i < labels.size(); ++i)
    t.units.push_back({0.1 * double(i), 0.1 * double(i + 1), labels[i], int(i) + 1});
  t.duration_s = 0.1 * double(labels.size());
  return t;
}

std::vector<std::string> visemes_of(const VisemeTrack& track) {
  std::vector<std::string> out;
  for (const VisemeKey& k : track.keys) out.push_back(k.viseme);
  return out;
}

std::string error_of(const PhoneTrack& track, VisemeSet set = VisemeSet::ovr15) {
  try {
    to_visemes(track, set);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
    return e.what();
  }
  return "";
}

// cmudict's phone list (../shared/data/phoneme/cmudict/cmudict.phones): every phone, with each
// stress digit cmudict writes on vowels, maps to an OVR viseme.
TEST(VisemeMap, EveryCmudictPhoneWithEveryStressMaps) {
  const std::string list = "phoneme/cmudict/cmudict.phones";
  FACECAP_SKIP_WITHOUT_SHARED_DATA(list);
  std::ifstream in(test::shared_data() / list);
  std::vector<std::string> labels;
  for (std::string phone, kind; in >> phone >> kind;) {
    labels.push_back(phone);
    if (kind == "vowel")
      for (const char* stress : {"0", "1", "2"}) labels.push_back(phone + stress);
  }
  ASSERT_EQ(labels.size(), 39u + 15u * 3u);  // 39 phones, 15 of them vowels
  const VisemeTrack v = to_visemes(track_of(PhoneSet::arpabet, labels), VisemeSet::ovr15);
  const std::vector<std::string> ovr = viseme_names(VisemeSet::ovr15);
  for (const VisemeKey& k : v.keys)
    EXPECT_NE(std::find(ovr.begin(), ovr.end(), k.viseme), ovr.end()) << k.unit << " -> " << k.viseme;
}

TEST(VisemeMap, ArpabetPhonesShowTheirMouths) {
  const VisemeTrack v = to_visemes(track_of(PhoneSet::arpabet, {"SIL", "P", "AA1", "M", "F", "IY", "+NSN+", "s", "AH0"}),
                                   VisemeSet::ovr15);
  EXPECT_EQ(visemes_of(v), (std::vector<std::string>{"viseme_sil", "viseme_PP", "viseme_aa", "viseme_PP", "viseme_FF",
                                                     "viseme_ih", "viseme_sil", "viseme_SS", "viseme_E"}));
  EXPECT_EQ(v.keys[2].unit, "AA1");
  EXPECT_EQ(v.keys[2].position, 3);
  EXPECT_DOUBLE_EQ(v.duration_s, 0.9);
}

// A diphthong is two keys, the glide over the last 40 % of the unit.
TEST(VisemeMap, DiphthongsGlide) {
  const VisemeTrack v = to_visemes(track_of(PhoneSet::arpabet, {"AY"}), VisemeSet::ovr15);
  ASSERT_EQ(v.keys.size(), 2u);
  EXPECT_EQ(v.keys[0].viseme, "viseme_aa");
  EXPECT_EQ(v.keys[1].viseme, "viseme_ih");
  EXPECT_NEAR(v.keys[0].end_s, 0.06, 1e-12);
  EXPECT_NEAR(v.keys[1].start_s, 0.06, 1e-12);
  EXPECT_EQ(v.keys[1].end_s, 0.1);
}

TEST(VisemeMap, UnknownPhonesNameTheSourceAndPosition) {
  const std::string why = error_of(track_of(PhoneSet::arpabet, {"SIL", "HH", "QQ"}));
  EXPECT_NE(why.find("test track"), std::string::npos) << why;
  EXPECT_NE(why.find("unit 3 ('QQ')"), std::string::npos) << why;
  EXPECT_NE(why.find("ARPAbet"), std::string::npos) << why;
  EXPECT_NE(error_of(track_of(PhoneSet::rhubarb, {"A", "Q"})).find("unit 2 ('Q')"), std::string::npos);
  EXPECT_NE(error_of(track_of(PhoneSet::viseme, {"viseme_aa", "viseme_zz"})).find("unit 2"), std::string::npos);
  EXPECT_NE(error_of(track_of(PhoneSet::espeak, {"h", "@", "W!"})).find("espeak-ng English"), std::string::npos);
}

TEST(VisemeMap, TimesGoingBackwardsAreRefused) {
  PhoneTrack t = track_of(PhoneSet::arpabet, {"P", "AA", "M"});
  t.units[2].start_s = 0.05;
  const std::string why = error_of(t);
  EXPECT_NE(why.find("unit 3"), std::string::npos) << why;
  EXPECT_NE(why.find("backwards"), std::string::npos) << why;
}

// The labels are what espeak-ng 1.51's phoneme events give for "hello world" (English voice) and
// for "こんにちは" with a kanji read through its language switch (Japanese voice).
TEST(VisemeMap, EspeakEnglishAndJapaneseMnemonics) {
  EXPECT_EQ(visemes_of(to_visemes(track_of(PhoneSet::espeak, {"h", "@", "l", "oU", "w", "3:", "l", "d", "_:", "l/2", "t#"}),
                                  VisemeSet::ovr15)),
            (std::vector<std::string>{"viseme_kk", "viseme_E", "viseme_nn", "viseme_oh", "viseme_ou", "viseme_ou",
                                      "viseme_RR", "viseme_nn", "viseme_DD", "viseme_sil", "viseme_nn", "viseme_DD"}));
  const VisemeTrack ja = to_visemes(
      track_of(PhoneSet::espeak, {"k", "o", "N", "n", "i", "t_s\\", "i", "(en)", "tS", "aI", "(ja)", "w", "a", "_:"}, "ja"),
      VisemeSet::japanese6);
  EXPECT_EQ(visemes_of(ja), (std::vector<std::string>{"viseme_e", "viseme_o", "viseme_N", "viseme_N", "viseme_i", "viseme_u",
                                                      "viseme_i", "viseme_u", "viseme_a", "viseme_i", "viseme_u", "viseme_a",
                                                      "neutral"}));
  EXPECT_NE(error_of(track_of(PhoneSet::espeak, {"a"}, "fr")).find("language 'fr'"), std::string::npos);
}

// Every label espeak-ng 1.51's phoneme events gave for the five clips' transcripts, pangrams and a
// list of hard words (its en and en-us voices) and for the kana syllabary with its long vowels,
// geminates and ん (its Japanese voice) maps.
TEST(VisemeMap, EveryMnemonicEspeakGaveMaps) {
  const std::vector<std::string> english = {
      "_", "_:", "t", "I", "s", "l", "3", "w", "u:", "n", "m", "k", "f", "d", "@", "oU", "j", "h", "eI", "N",
      "D", "3:", "r", "b", "T", "A@", "z", "tS", "r-", "i:", "g", "dZ", "a", "aU", "aI", "a#", "V", "U@", "S",
      "E", "A:", "@L", "0", "x", "p", "o@", "i", "i@", "i@3", "aI@", "Z", "U", "O@", "O:", "I2", "t#", "v", "e@",
      ";", "@-", "@2", "O2", "I#", "n-", "aI3", "t2", "_!", "_|", "?"};
  const std::vector<std::string> japanese = {
      "a", "o", "i", "u", "e", "k", "m", "t", "r`", "n", "p", "g", "b", "_j", "z", "s", "h", "C", "d", "j",
      "t_s\\", "s\\", "p\\", "d_z\\", "w", "v", "t_s", "N\\", "N", "u~", "_", "_:"};
  EXPECT_NO_THROW(to_visemes(track_of(PhoneSet::espeak, english), VisemeSet::ovr15));
  EXPECT_NO_THROW(to_visemes(track_of(PhoneSet::espeak, japanese, "ja"), VisemeSet::japanese6));
}

TEST(VisemeMap, RhubarbShapesInBothSets) {
  const std::vector<std::string> shapes = {"A", "B", "C", "D", "E", "F", "G", "H", "X"};
  EXPECT_EQ(visemes_of(to_visemes(track_of(PhoneSet::rhubarb, shapes), VisemeSet::ovr15)),
            (std::vector<std::string>{"viseme_PP", "viseme_SS", "viseme_E", "viseme_aa", "viseme_oh", "viseme_ou",
                                      "viseme_FF", "viseme_nn", "viseme_sil"}));
  EXPECT_EQ(visemes_of(to_visemes(track_of(PhoneSet::rhubarb, shapes), VisemeSet::japanese6)),
            (std::vector<std::string>{"viseme_N", "viseme_i", "viseme_e", "viseme_a", "viseme_o", "viseme_u", "viseme_N",
                                      "viseme_N", "neutral"}));
}

// A viseme CSV of one set read for the other goes through the likeness table both ways.
TEST(VisemeMap, VisemeNamesCrossBetweenTheSets) {
  EXPECT_EQ(visemes_of(to_visemes(track_of(PhoneSet::viseme, {"viseme_a", "viseme_i", "viseme_u", "viseme_e", "viseme_o", "neutral"}),
                                  VisemeSet::ovr15)),
            (std::vector<std::string>{"viseme_aa", "viseme_ih", "viseme_ou", "viseme_E", "viseme_oh", "neutral"}));
  EXPECT_EQ(visemes_of(to_visemes(track_of(PhoneSet::viseme, {"viseme_PP", "viseme_sil", "viseme_SS", "viseme_CH"}),
                                  VisemeSet::japanese6)),
            (std::vector<std::string>{"viseme_N", "neutral", "viseme_i", "viseme_u"}));
}

TEST(VisemeFallback, AModelLackingAVisemeShowsTheNearestItHasAndSaysSo) {
  const VisemeTrack track = to_visemes(track_of(PhoneSet::arpabet, {"SIL", "TH", "IH", "P"}), VisemeSet::ovr15);
  std::vector<std::string> targets = {"brow_raise"};
  for (const std::string& v : viseme_names(VisemeSet::ovr15))
    if (v != "viseme_TH" && v != "viseme_sil") targets.push_back(v);
  VisemeFallback fallback;
  const VisemeTrack shown = fall_back_to_model(track, targets, &fallback);
  EXPECT_EQ(visemes_of(shown), (std::vector<std::string>{"neutral", "viseme_DD", "viseme_ih", "viseme_PP"}));
  EXPECT_EQ(fallback.replaced.size(), 2u);
  EXPECT_EQ(fallback.report(), "the model has no viseme_TH (shown as viseme_DD), viseme_sil (shown as the neutral)");

  // No visemes at all: everything rests; a Japanese model shows its own six.
  EXPECT_EQ(visemes_of(fall_back_to_model(track, {"brow_raise"}, nullptr)),
            (std::vector<std::string>{"neutral", "neutral", "neutral", "neutral"}));
  EXPECT_EQ(visemes_of(fall_back_to_model(track, viseme_names(VisemeSet::japanese6), nullptr)),
            (std::vector<std::string>{"neutral", "viseme_N", "viseme_i", "viseme_N"}));
  VisemeFallback none;
  fall_back_to_model(track, viseme_names(VisemeSet::ovr15), &none);
  EXPECT_TRUE(none.replaced.empty());
  EXPECT_EQ(none.report(), "");
}

TEST(VisemeFallback, TheSetFollowsTheVisemesTheModelHas) {
  const std::vector<std::string> ovr = viseme_names(VisemeSet::ovr15), japanese = viseme_names(VisemeSet::japanese6);
  std::vector<std::string> both = ovr;
  both.insert(both.end(), japanese.begin(), japanese.end());
  EXPECT_EQ(viseme_set_for_model(ovr, "ja"), VisemeSet::ovr15);
  EXPECT_EQ(viseme_set_for_model(japanese, "en"), VisemeSet::japanese6);
  EXPECT_EQ(viseme_set_for_model(both, "ja"), VisemeSet::japanese6);
  EXPECT_EQ(viseme_set_for_model(both, "en"), VisemeSet::ovr15);
  EXPECT_EQ(viseme_set_for_model({"brow_raise"}, "ja"), VisemeSet::japanese6);
  EXPECT_EQ(viseme_set_for_model({"brow_raise"}, "en"), VisemeSet::ovr15);
}

}  // namespace
}  // namespace facecap::lipsync
