// Landmark files (fusion/landmark_files.h; docs/formats.md, "Landmark files"): iBUG .pts is 1-based
// and shifted to the project's pixels, the JSON's nulls leave points to the detector, and every
// malformed file is one facecap::Error naming it.
#include <gtest/gtest.h>

#include "facecap/core/error.h"
#include "facecap/fusion/ibug68.h"
#include "facecap/fusion/landmark_files.h"
#include "facecap/fusion/landmarks.h"
#include "test_support.h"

namespace facecap::fusion {
namespace {
namespace fs = std::filesystem;
using test::thrown_kind;

std::string pts_text(int points, int declared = 68) {
  std::string s = "version: 1\nn_points:  " + std::to_string(declared) + "\n{\n";
  for (int i = 0; i < points; ++i) s += std::to_string(10 + i) + ".5 " + std::to_string(200 - i) + ".25\n";
  return s + "}\n";
}

// The error a reader throws for `text` in a file called `name`, checked to be one line naming it.
Error read_error(const test::ScratchDir& dir, const std::string& name, const std::string& text) {
  test::write_text(dir / name, text);
  try {
    read_landmark_file(dir / name);
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind((dir / name).string() + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    return e;
  }
  ADD_FAILURE() << name << " was read without an error";
  return Error(ErrorKind::internal, name, "no error");
}

TEST(LandmarkFiles, PtsPointsAreOneBasedAndShiftedToPixelCentres) {
  test::ScratchDir dir("landmark-pts");
  test::write_text(dir / "a.pts", pts_text(68));
  const LandmarkOverrides p = read_pts(dir / "a.pts");
  ASSERT_EQ(p.size(), 68u);
  for (int i = 0; i < 68; ++i) {
    ASSERT_TRUE(p[i].has_value());
    EXPECT_DOUBLE_EQ(p[i]->x, 10 + i + 0.5 - 1.0);
    EXPECT_DOUBLE_EQ(p[i]->y, 200 - i + 0.25 - 1.0);
  }
}

TEST(LandmarkFiles, PtsAndJsonRoundTrip) {
  test::ScratchDir dir("landmark-roundtrip");
  LandmarkOverrides points;
  for (int i = 0; i < 68; ++i) points.push_back(cv::Point2d(3.125 * i, 700.0 - 0.5 * i));
  write_landmark_file(dir / "a.pts", points);
  LandmarkOverrides with_gaps = points;
  with_gaps[5].reset();
  with_gaps[67].reset();
  write_landmark_file(dir / "b.json", with_gaps, {std::vector<std::string>(68, "operator"), cv::Rect2d(1, 2, 3, 4)});
  const LandmarkOverrides a = read_landmark_file(dir / "a.pts"), b = read_landmark_file(dir / "b.json");
  ASSERT_EQ(a.size(), 68u);
  ASSERT_EQ(b.size(), 68u);
  for (int i = 0; i < 68; ++i) {
    EXPECT_NEAR(a[i]->x, points[i]->x, 1e-6);  // .pts keeps six decimals
    EXPECT_NEAR(a[i]->y, points[i]->y, 1e-6);
    EXPECT_EQ(b[i].has_value(), with_gaps[i].has_value()) << i;
    if (b[i]) {
      EXPECT_EQ(*b[i], *with_gaps[i]);
    }
  }
}

TEST(LandmarkFiles, AWrongPointCountIsMalformedNamingTheFile) {
  test::ScratchDir dir("landmark-count");
  EXPECT_EQ(read_error(dir, "short.pts", pts_text(67, 67)).kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "long.pts", pts_text(69, 69)).kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "declared.pts", pts_text(67)).kind(), ErrorKind::malformed);  // n_points says 68
  EXPECT_NE(std::string(read_error(dir, "short2.pts", pts_text(67, 67)).what()).find("67 points"), std::string::npos);
  EXPECT_EQ(read_error(dir, "short.json", R"({"format": "facecap-landmarks2d", "version": 1, "points": [[1, 2], null]})").kind(),
            ErrorKind::malformed);
}

TEST(LandmarkFiles, GarbageIsMalformedNamingTheFile) {
  test::ScratchDir dir("landmark-garbage");
  EXPECT_EQ(read_error(dir, "empty.pts", "").kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "binary.pts", std::string("\x89PNG\r\n\x1a\n\0\0", 10)).kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "words.pts", "version: 1\nn_points: 68\n{\n1 two\n}\n").kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "unclosed.pts", pts_text(68).substr(0, pts_text(68).size() - 2)).kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "nan.pts", "version: 1\nn_points: 68\n{\nnan 1\n}\n").kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "trailing.pts", "version: 1\nn_points: 68\n{\n1x 2\n}\n").kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "v2.pts", "version: 2\nn_points: 68\n{\n}\n").kind(), ErrorKind::unsupported_version);
  EXPECT_EQ(read_error(dir, "broken.json", "{\"format\": ").kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "other.json", R"({"format": "facecap-landmarks", "version": 1})").kind(),
            ErrorKind::unsupported_version);
  std::string bad_entry = R"({"format": "facecap-landmarks2d", "version": 1, "points": [)";
  for (int i = 0; i < 68; ++i) bad_entry += i == 3 ? "[1, \"x\"]," : "[1, 2],";
  bad_entry.back() = ']';
  EXPECT_EQ(read_error(dir, "entry.json", bad_entry + "}").kind(), ErrorKind::malformed);
  EXPECT_EQ(read_error(dir, "a.txt", pts_text(68)).kind(), ErrorKind::usage);
  EXPECT_EQ(thrown_kind([&] { read_landmark_file(dir / "missing.pts"); }), ErrorKind::file_not_found);
}

TEST(LandmarkFiles, PtsCannotLeaveAPointToTheDetector) {
  test::ScratchDir dir("landmark-pts-gap");
  LandmarkOverrides points(68, cv::Point2d(1, 1));
  points[10].reset();
  EXPECT_EQ(thrown_kind([&] { write_landmark_file(dir / "a.pts", points); }), ErrorKind::usage);
  EXPECT_FALSE(fs::exists(dir / "a.pts"));
}

TEST(LandmarkFiles, ATakesFileIsNamePtsOrNameJsonButNotBoth) {
  test::ScratchDir dir("landmark-takes");
  test::write_text(dir / "neutral.pts", pts_text(68));
  test::write_text(dir / "brow_raise.json", "{}");
  EXPECT_EQ(take_landmark_file(dir.path(), "neutral"), dir / "neutral.pts");
  EXPECT_EQ(take_landmark_file(dir.path(), "brow_raise"), dir / "brow_raise.json");
  EXPECT_FALSE(take_landmark_file(dir.path(), "eyes_close").has_value());
  test::write_text(dir / "neutral.json", "{}");
  EXPECT_EQ(thrown_kind([&] { take_landmark_file(dir.path(), "neutral"); }), ErrorKind::inconsistent);
}

TEST(LandmarkFiles, AFileWithEveryPointNeedsNoDetector) {
  LandmarkOverrides points(68, cv::Point2d(4, 5));
  const auto all = all_from_operator(points);
  ASSERT_TRUE(all.has_value());
  EXPECT_EQ(all->points.size(), 68u);
  EXPECT_FALSE(all->face_box.has_value());
  for (LandmarkSource s : all->sources) EXPECT_EQ(s, LandmarkSource::operator_file);
  points[0].reset();
  EXPECT_FALSE(all_from_operator(points).has_value());
}

TEST(Ibug68, TheMirrorSwapsLeftAndRightAndIsItsOwnInverse) {
  constexpr auto m = ibug_mirror();
  for (int i = 0; i < kIbugPoints; ++i) {
    EXPECT_EQ(m[m[i]], i) << i;
    EXPECT_EQ(ibug_region(m[i]), ibug_region(i)) << i;
  }
  EXPECT_EQ(m[kIbugOuterEyeRight], kIbugOuterEyeLeft);
  EXPECT_EQ(m[0], 16);
  EXPECT_EQ(m[48], 54);  // mouth corners
  EXPECT_EQ(m[30], 30);  // nose tip
  EXPECT_EQ(m[57], 57);  // lower lip's middle
  EXPECT_EQ(m[39], 42);  // inner eye corners
  EXPECT_EQ(m[41], 46);  // lower lids
}

}  // namespace
}  // namespace facecap::fusion
