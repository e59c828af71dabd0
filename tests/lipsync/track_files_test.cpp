// The track readers (track_files.h) on the real pocketsphinx alignments of ../shared/data and on
// Rhubarb Lip Sync's and the viseme CSV's documented layouts.
#include <gtest/gtest.h>

#include <cstdint>

#include "alignment_clips.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/lipsync/track_files.h"
#include "test_support.h"

namespace facecap::lipsync {
namespace {

// The message of the facecap::Error (malformed) that reading `path` throws.
std::string refusal(const std::filesystem::path& path) {
  try {
    read_track_file(path);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed) << e.what();
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

// Phone counts and lengths are the ones SOURCE.txt gives for the five clips.
TEST(TrackFiles, ReadsTheFiveRealPocketsphinxAlignments) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(test::kAlignmentFolder);
  const std::vector<std::tuple<std::string, std::size_t, double>> clips = {
      {"0870", 80, 7.10}, {"0880", 28, 2.99}, {"0890", 54, 5.30}, {"0920", 69, 6.05}, {"0930", 34, 3.29}};
  for (const auto& [id, phones, length] : clips) {
    const PhoneTrack t = read_pocketsphinx_json(test::alignment_clip(id, ".phone.json"));
    EXPECT_EQ(t.set, PhoneSet::arpabet);
    EXPECT_EQ(t.units.size(), phones) << id;
    EXPECT_NEAR(t.duration_s, length, 1e-9) << id;
    EXPECT_EQ(t.units.front().label, "SIL") << id;
    EXPECT_EQ(t.units.front().position, 1);
    EXPECT_EQ(t.units.back().position, int(phones));
  }
  // SOURCE.txt: 0880 "he was not ...": SIL 0.00+0.21, HH 0.21+0.06, IY 0.27+0.06, W 0.33+0.08.
  const PhoneTrack t = read_track_file(test::alignment_clip("0880", ".phone.json"));
  ASSERT_GE(t.units.size(), 4u);
  EXPECT_EQ(t.units[1].label, "HH");
  EXPECT_NEAR(t.units[1].start_s, 0.21, 1e-9);
  EXPECT_NEAR(t.units[3].end_s, 0.41, 1e-9);
  EXPECT_EQ(t.units[3].label, "W");
}

// The clips' word alignments (*.json) have no phones to show.
TEST(TrackFiles, AWordAlignmentIsRefused) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(test::kAlignmentFolder);
  const std::string why = refusal(test::alignment_clip("0880", ".json"));
  EXPECT_NE(why.find("has no phones"), std::string::npos) << why;
  EXPECT_NE(why.find("-0880.json"), std::string::npos) << why;
}

// Rhubarb's README gives this 'Hi' in both layouts; the TSV's last line is the recording's end.
TEST(TrackFiles, RhubarbJsonAndTsvGiveTheSameCues) {
  test::ScratchDir dir("lipsync_rhubarb");
  test::write_text(dir / "hi.json", R"({"metadata": {"soundFile": "hi.wav", "duration": 0.47},
    "mouthCues": [{"start": 0.00, "end": 0.05, "value": "X"}, {"start": 0.05, "end": 0.27, "value": "D"},
                  {"start": 0.27, "end": 0.31, "value": "C"}, {"start": 0.31, "end": 0.43, "value": "B"},
                  {"start": 0.43, "end": 0.47, "value": "X"}]})");
  test::write_text(dir / "hi.tsv", "0.00\tX\n0.05\tD\n0.27\tC\n0.31\tB\n0.43\tX\n0.47\tX\n");
  const PhoneTrack json = read_track_file(dir / "hi.json");
  const PhoneTrack tsv = read_track_file(dir / "hi.tsv");
  EXPECT_EQ(json.set, PhoneSet::rhubarb);
  EXPECT_EQ(tsv.set, PhoneSet::rhubarb);
  EXPECT_DOUBLE_EQ(json.duration_s, 0.47);
  EXPECT_DOUBLE_EQ(tsv.duration_s, 0.47);
  ASSERT_EQ(json.units.size(), 5u);
  ASSERT_EQ(tsv.units.size(), 6u);  // the end line as a unit of no length
  for (std::size_t i = 0; i < json.units.size(); ++i) {
    EXPECT_EQ(json.units[i].label, tsv.units[i].label);
    EXPECT_DOUBLE_EQ(json.units[i].start_s, tsv.units[i].start_s);
    EXPECT_DOUBLE_EQ(json.units[i].end_s, tsv.units[i].end_s);
    EXPECT_EQ(tsv.units[i].position, int(i) + 1);  // its line
  }
  EXPECT_EQ(tsv.units.back().start_s, tsv.units.back().end_s);
}

TEST(TrackFiles, VisemeCsvWithHeaderCommentsAndCarriageReturns) {
  test::ScratchDir dir("lipsync_csv");
  test::write_text(dir / "speech.csv",
                   "time,viseme\r\n# a comment\r\n0.0,viseme_sil\r\n\r\n0.2, viseme_PP\r\n0.3,viseme_aa\r\n0.6,neutral\r\n");
  const PhoneTrack t = read_track_file(dir / "speech.csv");
  EXPECT_EQ(t.set, PhoneSet::viseme);
  ASSERT_EQ(t.units.size(), 4u);
  EXPECT_EQ(t.units[1].label, "viseme_PP");
  EXPECT_EQ(t.units[1].position, 5);
  EXPECT_DOUBLE_EQ(t.units[1].end_s, 0.3);
  EXPECT_DOUBLE_EQ(t.duration_s, 0.6);
  // Without an extension the first line tells the layout.
  test::write_text(dir / "speech", "0.0,viseme_sil\n0.5,viseme_sil\n");
  EXPECT_EQ(read_track_file(dir / "speech").set, PhoneSet::viseme);
}

TEST(TrackFiles, BadLinesAndBackwardTimesNameTheLine) {
  test::ScratchDir dir("lipsync_bad_tracks");
  test::write_text(dir / "back.csv", "time,viseme\n0.0,viseme_sil\n0.5,viseme_PP\n0.4,viseme_aa\n");
  std::string why = refusal(dir / "back.csv");
  EXPECT_NE(why.find("back.csv: line 4"), std::string::npos) << why;
  EXPECT_NE(why.find("backwards"), std::string::npos) << why;
  test::write_text(dir / "nan.tsv", "0.0\tX\nsoon\tA\n");
  why = refusal(dir / "nan.tsv");
  EXPECT_NE(why.find("line 2: 'soon' is not a time"), std::string::npos) << why;
  test::write_text(dir / "inf.csv", "0,viseme_sil\ninf,viseme_aa\n");
  EXPECT_NE(refusal(dir / "inf.csv").find("line 2"), std::string::npos);
  test::write_text(dir / "two.csv", "0,viseme_sil,viseme_aa\n");
  EXPECT_NE(refusal(dir / "two.csv").find("line 1"), std::string::npos);
  test::write_text(dir / "empty.csv", "time,viseme\n");
  EXPECT_NE(refusal(dir / "empty.csv").find("no timed lines"), std::string::npos);
  test::write_text(dir / "prose.txt", "hello world\n");
  EXPECT_NE(refusal(dir / "prose.txt").find("is not a speech track"), std::string::npos);
  EXPECT_EQ(test::thrown_kind([&] { read_track_file(dir / "missing.csv"); }), ErrorKind::file_not_found);
}

TEST(TrackFiles, BadJsonNamesTheEntry) {
  test::ScratchDir dir("lipsync_bad_json");
  test::write_text(dir / "cut.json", R"({"b": 0, "d": 1, "w": [{"b": 0, "d": 1, "t": "pa", "w": [{"b": 0)");
  EXPECT_NE(refusal(dir / "cut.json").find("is not JSON"), std::string::npos);
  test::write_text(dir / "text_time.json",
                   R"({"b": 0, "d": 1, "w": [{"b": 0, "d": 1, "t": "pa", "w": [
                         {"b": 0, "d": 0.5, "t": "P"}, {"b": "late", "d": 0.5, "t": "AA"}]}]})");
  std::string why = refusal(dir / "text_time.json");
  EXPECT_NE(why.find("phone 2: 'b' must be a number"), std::string::npos) << why;
  test::write_text(dir / "back.json",
                   R"({"b": 0, "d": 1, "w": [{"b": 0, "d": 1, "t": "pa", "w": [
                         {"b": 0.5, "d": 0.5, "t": "P"}, {"b": 0.2, "d": 0.2, "t": "AA"}]}]})");
  why = refusal(dir / "back.json");
  EXPECT_NE(why.find("unit 2 ('AA')"), std::string::npos) << why;
  test::write_text(dir / "cue.json", R"({"mouthCues": [{"start": 0, "end": 0.1, "value": "X"}, {"start": 0.1, "value": "A"}]})");
  why = refusal(dir / "cue.json");
  EXPECT_NE(why.find("cue 2: 'end' must be a number"), std::string::npos) << why;
}

// No damage to a file makes a reader crash or accept nonsense silently: a real alignment cut
// short anywhere, or with bytes overwritten, is read or refused with a facecap::Error.
TEST(TrackFiles, DamagedFilesAreReadOrRefusedNeverCrash) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(test::kAlignmentFolder);
  const std::string real = read_file(test::alignment_clip("0880", ".phone.json"));
  test::ScratchDir dir("lipsync_damaged");
  std::uint32_t seed = 17;
  auto next = [&seed] { return seed = seed * 1664525u + 1013904223u; };
  for (int trial = 0; trial < 100; ++trial) {
    std::string damaged = real;
    if (trial % 2 == 0) {
      damaged.resize(next() % real.size());
    } else {
      for (int k = 0; k < 4; ++k) damaged[next() % damaged.size()] = char(next() % 256);
    }
    const std::string name = trial % 4 < 2 ? "damaged.json" : "damaged.csv";
    test::write_text(dir / name, damaged);
    try {
      const PhoneTrack t = read_track_file(dir / name);
      EXPECT_NO_THROW(validate_track(t));
    } catch (const Error& e) {
      EXPECT_EQ(e.kind(), ErrorKind::malformed) << e.what();
    }
  }
}

}  // namespace
}  // namespace facecap::lipsync
