// Registration on a statue (`facecap sim session --head-motion 0`): the virtual subject holds its
// head exactly still, so every motion registration finds is its own error, graded without any
// ground truth. 320x256, the neutral and the nose wrinkling, the rig solved from the session's own
// calibration captures; no landmarks: the take is aligned to the neutral over the whole scan, which
// the ICP's shrinking correspondence distance (scan_alignment.h) must keep from following the
// wrinkling nose and cheeks.
#include <gtest/gtest.h>

#include <iostream>

#include "facecap/session/session.h"
#include "facecap/fusion/registration.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace facecap;

namespace {

struct Statue {
  test::ScratchDir dir{"fusion_registration_statue"};
  fs::path path = dir / "session";
  Rig rig;
  fusion::TakeCapture neutral_take, take;
  fusion::TakeRegistration neutral, registered;

  Statue() {
    auto r = test::run_facecap({"sim", "session", "--out", path.string(), "--size", "320x256", "--head-motion", "0",
                                "--takes", "neutral,nose_wrinkle"},
                               300);
    if (r.exit_code != 0) throw std::runtime_error("sim session: " + r.err);
    r = test::run_facecap({"calib", "rig", "--board", (path / "calibration" / "board.yaml").string(), "--captures",
                           (path / "calibration").string(), "--out", (dir / "rig.yaml").string()});
    if (r.exit_code != 0) throw std::runtime_error("calib rig: " + r.err);
    rig = read_rig_file(dir / "rig.yaml");
    const session::Session recorded = session::read_session(path);
    neutral_take = fusion::read_take(recorded.photo_path("neutral").parent_path(), "neutral", rig);
    take = fusion::read_take(recorded.photo_path("nose_wrinkle").parent_path(), "nose_wrinkle", rig);
    neutral = fusion::register_neutral(neutral_take, rig);
    registered = fusion::register_take(take, cv::Mat(), neutral_take, neutral, cv::Mat(), rig);
  }
};

// The motion's displacement at the face (0.7 m in front of the rig), mm.
double mm_at_face(const Rigid3d& motion) {
  const Eigen::Vector3d c(0, 0, 0.7);
  return (motion * c - c).norm() * 1000;
}

// No motion between photo and scan. Measured (seed 1): 0.34 deg, 0.46 mm (neutral) and 0.17 deg,
// 0.30 mm (nose_wrinkle) at the face, with each take attempt's noise seeded by its take; 0.14 and
// 0.15 deg with the noise before that seeding, so at 320x256 the angle moves by tenths of a degree
// with the noise alone. The bounds, 0.5 deg and 0.6 mm (half a photo pixel at 320x256), hold the
// method's bias without the head's motion on top.
void photo_vs_scan_finds_no_motion(const Statue& s) {
  SCOPED_TRACE("photo vs scan");
  for (const fusion::TakeRegistration* r : {&s.neutral, &s.registered}) {
    const Rigid3d& m = r->photo_scan.photo_from_scan;
    std::cout << r->take << ": " << r->photo_scan.FullReport() << "  " << m.angle() * 180 / M_PI << " deg, "
              << mm_at_face(m) << " mm at the face\n";
    EXPECT_LT(m.angle() * 180 / M_PI, 0.5) << r->take;
    EXPECT_LT(mm_at_face(m), 0.6) << r->take;
  }
}

// No motion between the takes either, and no landmarks: the whole-scan alignment must not follow
// the expression much. Measured with the noise of each take attempt seeded by its take (seed 1):
// 0.46 deg, 0.44 mm at the face, 99.3 % inliers at 0.18 mm RMS; with the noise before that seeding
// it was 0.07 deg, 0.14 mm. So the wrinkling nose still pulls the landmark-free alignment by a few
// tenths of a degree, depending on the noise (the build aligns over the landmarks' rigid areas
// instead). The bounds, 0.6 deg and 0.5 mm at the face, hold that pull inside the final models'
// 0.5 mm (docs/accuracy.md) and fail a real regression.
void neutral_from_take_finds_no_motion(const Statue& s) {
  SCOPED_TRACE("neutral from take");
  const Rigid3d& m = s.registered.neutral_from_take;
  std::cout << s.registered.FullReport() << "  " << m.angle() * 180 / M_PI << " deg, " << mm_at_face(m)
            << " mm at the face\n";
  EXPECT_LT(m.angle() * 180 / M_PI, 0.6);
  EXPECT_LT(mm_at_face(m), 0.5);
}

// One session for both checks (CTest runs each TEST in a process of its own).
TEST(FusionRegistrationStatue, HeadHeldStill) {
  const Statue s;
  photo_vs_scan_finds_no_motion(s);
  neutral_from_take_finds_no_motion(s);
}

}  // namespace
