// Per-frame weights as CSV (weights_csv.h) read back: the header names the targets, each row is a
// frame's time and weights; names a spreadsheet would split are quoted.
#include <gtest/gtest.h>

#include <sstream>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"
#include "facecap/lipsync/weights_csv.h"
#include "hand_made_tracks.h"
#include "test_support.h"

namespace facecap::lipsync {
namespace {

std::vector<std::string> split_row(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

TEST(WeightsCsv, EveryFrameReadsBackWithItsTimeAndWeights) {
  test::ScratchDir dir("weights-csv");
  const WeightTrack track = test::speech_like_track(25, 0.8);
  write_weights_csv(dir / "w.csv", track);
  std::istringstream in(read_file(dir / "w.csv"));
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "time,viseme_PP,viseme_aa");
  int f = 0;
  for (; std::getline(in, line); ++f) {
    const auto fields = split_row(line);
    ASSERT_EQ(fields.size(), 3u) << line;
    ASSERT_LT(f, track.frame_count());
    EXPECT_NEAR(std::stod(fields[0]), f / 25.0, 1e-6);
    // Six significant digits (weights_csv.cpp): within 1e-6 of weights in [0, 1].
    EXPECT_NEAR(std::stod(fields[1]), track.frames[static_cast<std::size_t>(f)][0], 1e-6) << line;
    EXPECT_NEAR(std::stod(fields[2]), track.frames[static_cast<std::size_t>(f)][1], 1e-6) << line;
  }
  EXPECT_EQ(f, track.frame_count());
}

TEST(WeightsCsv, NamesWithCommasOrQuotesAreQuotedAndBadTracksRefused) {
  WeightTrack track = test::speech_like_track(30, 0.1);
  track.targets = {"lab, \"wide\" smile", "viseme_aa"};
  const std::string csv = format_weights_csv(track);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "time,\"lab, \"\"wide\"\" smile\",viseme_aa");
  track.frames[1].pop_back();
  try {
    format_weights_csv(track);
    ADD_FAILURE() << "a frame short of a weight was written";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
    EXPECT_NE(std::string(e.what()).find("frame 1"), std::string::npos) << e.what();
  }
  track = test::speech_like_track(30, 0.1);
  track.targets[1] = track.targets[0];
  EXPECT_EQ(test::thrown_kind([&] { format_weights_csv(track); }), ErrorKind::malformed);
}

}  // namespace
}  // namespace facecap::lipsync
