// The landmark detector on the virtual rig's photos, graded against the rig's ground truth (only the
// points the photo camera sees): five takes at 640x512 (neutral, mouth open wide, eyes closed, brows
// raised, the viseme 'oh') and the neutral at 320x256. Figures: docs/accuracy.md, "Landmarks".
// Each fixture renders its photos once per test process.
#include <gtest/gtest.h>

#include <iostream>
#include <opencv2/imgproc.hpp>

#include "facecap/fusion/ibug68.h"
#include "facecap/fusion/landmarks.h"
#include "landmark_measures.h"
#include "rig_shots.h"

namespace facecap::fusion {
namespace {
using test::RigShot;

class RigLandmarks : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    shots_ = new std::vector<RigShot>(
        test::render_rig_shots(640, 512, {"neutral", "mouth_open_wide", "eyes_close", "brow_raise", "viseme_oh"}));
    for (RigShot& s : test::render_rig_shots(320, 256, {"neutral"})) shots_->push_back(std::move(s));
    detector_ = new LandmarkDetector(LandmarkDetector::load_default());
  }
  static void TearDownTestSuite() {
    delete shots_;
    delete detector_;
  }
  static std::string name(const RigShot& s) { return s.expression + "@" + std::to_string(s.photo.cols); }
  static test::LandmarkErrors errors(const RigShot& s, const FaceLandmarks& found) {
    return test::landmark_errors(found.points, s.truth, s.visible);
  }
  static std::vector<RigShot>* shots_;
  static LandmarkDetector* detector_;
};
std::vector<RigShot>* RigLandmarks::shots_ = nullptr;
LandmarkDetector* RigLandmarks::detector_ = nullptr;

// 10 % of the outer-eye-corner distance is 300-W's failure threshold (landmark_menpo_test.cpp);
// the detector measures 6.1-7.1 % here. The inner points' mean, in millimetres on the face: the
// network's input pixel is about 1.4 mm of face whatever the photo's size, its inner points land
// within 3-4 input pixels (4.6-5.6 mm measured), and the rig's ground truth sits about 3 mm to one
// side of the features the photo shows (the mean offset printed: the mirror average makes the
// detector symmetric, so the offset is the truth's); 7 mm is 5 input pixels.
TEST_F(RigLandmarks, ErrorsAgainstTheRigsGroundTruthAreWithinBounds) {
  for (const RigShot& s : *shots_) {
    const FaceLandmarks found = detector_->detect(s.photo, name(s));
    ASSERT_TRUE(found.face_box.has_value());
    const test::LandmarkErrors e = errors(s, found);
    std::cout << name(s) << " (" << s.mm_per_px << " mm/px): " << test::describe(e, s.mm_per_px) << "\n";
    EXPECT_GE(e.compared, 60) << name(s);  // a few jaw points hide behind the cheek
    EXPECT_LT(e.normalised, 0.10) << name(s);
    EXPECT_LT(e.inner_mean_px * s.mm_per_px, 7.0) << name(s);
  }
}

// The jaw step (landmark_refine.h) helps on the rig's photos, where the jaw line is the edge of a
// lit face against a dark background; it stays off by default because it does not on menpo's real
// faces (landmark_menpo_test.cpp; docs/accuracy.md, "Landmarks").
TEST_F(RigLandmarks, JawRefinementHelpsTheJawLineOfTheRigsPhotos) {
  LandmarkDetectorOptions on_options;
  on_options.refine.jaw = true;
  LandmarkDetector on(LandmarkNet::load_default(), FaceFinder(kDebianFaceCascade), on_options);
  double with = 0, without = 0;
  for (const RigShot& s : *shots_) {
    const double j_on = errors(s, on.detect(s.photo, name(s))).region_mean_px.at("jaw");
    const double j_off = errors(s, detector_->detect(s.photo, name(s))).region_mean_px.at("jaw");
    std::cout << name(s) << ": jaw " << j_off << " px unrefined, " << j_on << " px refined\n";
    with += j_on;
    without += j_off;
  }
  EXPECT_LT(with, without);
}

// One neutral photo at 320x256: enough for what does not grade accuracy.
class RigNeutralPhoto : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    shot_ = new RigShot(test::render_rig_shots(320, 256, {"neutral"}).front());
    detector_ = new LandmarkDetector(LandmarkDetector::load_default());
  }
  static void TearDownTestSuite() {
    delete shot_;
    delete detector_;
  }
  static test::LandmarkErrors errors(const cv::Mat& photo) {
    return test::landmark_errors(detector_->detect(photo, "neutral").points, shot_->truth, shot_->visible);
  }
  static RigShot* shot_;
  static LandmarkDetector* detector_;
};
RigShot* RigNeutralPhoto::shot_ = nullptr;
LandmarkDetector* RigNeutralPhoto::detector_ = nullptr;

// A grey photo (the rig's cameras may be monochrome) is found as well as the colour one: the
// network reads grey as equal RGB, which moves its points by a fraction of an input pixel.
TEST_F(RigNeutralPhoto, AGreyPhotoIsFoundAsWellAsItsColourOne) {
  const RigShot& s = *shot_;
  cv::Mat grey;
  cv::cvtColor(s.photo, grey, cv::COLOR_BGR2GRAY);
  const test::LandmarkErrors colour = errors(s.photo);
  const test::LandmarkErrors mono = errors(grey);
  std::cout << "grey neutral@320: " << test::describe(mono, s.mm_per_px) << "\n";
  EXPECT_LT(mono.normalised, 0.10);
  EXPECT_LT(std::abs(mono.mean_px - colour.mean_px), 0.25 * colour.mean_px);
}

// A 16-bit photo is the 8-bit one scaled: the detector reads it at 8 bits and finds the same points.
TEST_F(RigNeutralPhoto, ASixteenBitPhotoGivesTheEightBitPoints) {
  cv::Mat wide;
  shot_->photo.convertTo(wide, CV_16U, 257);
  const FaceLandmarks eight = detector_->detect(shot_->photo, "neutral"), sixteen = detector_->detect(wide, "neutral");
  for (int i = 0; i < kIbugPoints; ++i) EXPECT_EQ(sixteen.points[i], eight.points[i]) << i;
}

// An operator's points replace the detector's one by one; the others stay the detector's.
TEST_F(RigNeutralPhoto, OperatorPointsOverrideTheDetectorPointByPoint) {
  const RigShot& s = *shot_;
  const FaceLandmarks plain = detector_->detect(s.photo, "neutral");
  LandmarkOverrides overrides(kIbugPoints);
  overrides[30] = cv::Point2d(101.5, 202.25);
  overrides[48] = plain.points[48] + cv::Point2d(3, -2);
  const FaceLandmarks mixed = detector_->detect(s.photo, "neutral", overrides);
  for (int i = 0; i < kIbugPoints; ++i) {
    if (overrides[i]) {
      EXPECT_EQ(mixed.points[i], *overrides[i]) << i;
      EXPECT_EQ(mixed.sources[i], LandmarkSource::operator_file) << i;
    } else {
      EXPECT_EQ(mixed.points[i], plain.points[i]) << i;
      EXPECT_EQ(mixed.sources[i], LandmarkSource::detector) << i;
    }
  }
}

}  // namespace
}  // namespace facecap::fusion
