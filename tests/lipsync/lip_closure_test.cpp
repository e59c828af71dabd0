// The lips close at every P, B and M of the five real alignments, measured on the blended mesh:
// the virtual rig's ground-truth model (sim/truth_model.h) blended by blend's GeometryBlender
// with the weights of viseme_weights (coarticulation.h), 30 fps.
#include <gtest/gtest.h>

#include <cstdio>

#include "alignment_clips.h"
#include "facecap/blend/geometry.h"
#include "facecap/blend/model.h"
#include "facecap/lipsync/coarticulation.h"
#include "facecap/lipsync/track_files.h"
#include "facecap/lipsync/viseme_map.h"
#include "facecap/sim/subject.h"
#include "facecap/sim/truth_model.h"

namespace facecap::lipsync {
namespace {

// iBUG 300-W's inner-lip midpoints, 63 (upper) and 67 (lower), counted from 0.
constexpr int kUpperInnerLip = 62, kLowerInnerLip = 66;

struct LipModel {
  blend::Model model;
  int upper = -1, lower = -1;  // the inner-lip midpoints' vertices
};

// The model's vertex nearest to the subject's landmark on its open viseme_aa face, where the lips
// are apart so that each midpoint finds a vertex of its own lip.
int vertex_at_landmark(const sim::Subject& subject, const sim::FaceState& open, const blend::Model& model, int landmark) {
  const Rigid3d rig_from_head = sim::default_head_pose(sim::TruthModelOptions{}.subject_distance_m);
  const Eigen::Vector3f at = (rig_from_head * subject.point(open, open.landmarks[std::size_t(landmark)])).cast<float>();
  const Eigen::Matrix3Xf& positions = model.targets[std::size_t(model.find("viseme_aa"))].positions;
  int nearest = -1;
  (positions.colwise() - at).colwise().squaredNorm().minCoeff(&nearest);
  return nearest;
}

// Built once per process: the subject at the smallest texture size (geometry is all that is
// measured). The model's own landmark vertices are used when it has them (a model `facecap
// build` wrote); the ground-truth model has none, so the subject's landmarks place them.
const LipModel& lip_model() {
  static const LipModel built = [] {
    sim::SubjectOptions so = sim::subject_files({});
    so.texture_size = 64;
    const sim::Subject subject(so);
    sim::TruthModelOptions options;
    options.texture_size = 64;
    LipModel m{sim::make_truth_model(subject, options)};
    if (m.model.landmarks && m.model.landmarks->scheme == "ibug68") {
      m.upper = m.model.landmarks->vertices[kUpperInnerLip];
      m.lower = m.model.landmarks->vertices[kLowerInnerLip];
    } else {
      const sim::FaceState open = subject.face("viseme_aa");
      m.upper = vertex_at_landmark(subject, open, m.model, kUpperInnerLip);
      m.lower = vertex_at_landmark(subject, open, m.model, kLowerInnerLip);
    }
    return m;
  }();
  return built;
}

std::vector<std::string> target_names(const blend::Model& model) {
  std::vector<std::string> names;
  for (const blend::Face& f : model.targets) names.push_back(f.name);
  return names;
}

// The distance between the inner-lip midpoints at each frame of `w`, metres.
std::vector<double> mouth_openings(const LipModel& m, const WeightTrack& w) {
  const blend::GeometryBlender blender(m.model);
  Eigen::Matrix3Xf positions;
  std::vector<double> out;
  for (const std::vector<float>& frame : w.frames) {
    blender.blend_positions(frame, &positions);
    out.push_back((positions.col(m.upper) - positions.col(m.lower)).norm());
  }
  return out;
}

double smallest(const std::vector<double>& v, test::FrameRange r) {
  double s = 1e9;
  for (int f = r.first; f <= r.last; ++f) s = std::min(s, v[std::size_t(f)]);
  return s;
}

double largest(const std::vector<double>& v, test::FrameRange r) {
  double s = 0;
  for (int f = r.first; f <= r.last; ++f) s = std::max(s, v[std::size_t(f)]);
  return s;
}

// The inner-lip gap of a model target, metres.
double target_gap(const LipModel& m, const std::string& target) {
  const Eigen::Matrix3Xf& p = m.model.targets[std::size_t(m.model.find(target))].positions;
  return (p.col(m.upper) - p.col(m.lower)).norm();
}

// At every P, B and M the inner-lip gap is the smallest within 100 ms either side of the phone,
// and the mouth opens around it (by at least 3 mm: each of these closures has a vowel within
// 100 ms). With a PP weight of 0.8 or more the gap is at most 0.8 of viseme_PP's own gap plus 0.2
// of the widest viseme's (the blend is a weighted sum of the targets' lip vectors, so the
// triangle inequality bounds its length); the virtual subject's PP keeps its lips as far apart as
// its neutral does (about 5 mm between the inner-lip landmarks), so "closed" is that gap.
// Measured (docs/accuracy.md, "Lip-sync: closures"): at most 6.46 mm at a closure, bound 8.45 mm,
// PP's own 5.23 mm, and at least 11.4 mm open within 100 ms.
TEST(LipClosure, LipsAreClosestAtEveryRealBilabial) {
  FACECAP_SKIP_WITHOUT_SHARED_DATA(test::kAlignmentFolder);
  const LipModel& m = lip_model();
  ASSERT_GE(m.model.find("viseme_PP"), 0);
  const std::vector<std::string> targets = target_names(m.model);
  double widest = 0;
  for (const std::string& v : viseme_names(VisemeSet::ovr15)) widest = std::max(widest, target_gap(m, v));
  const double closed_bound = 0.8 * target_gap(m, "viseme_PP") + 0.2 * widest;
  int closures = 0;
  double most_closed = 0, least_open = 1e9;
  for (const std::string& id : test::kAlignmentClips) {
    const PhoneTrack phones = read_pocketsphinx_json(test::alignment_clip(id, ".phone.json"));
    VisemeFallback fallback;
    const VisemeTrack visemes = fall_back_to_model(to_visemes(phones, VisemeSet::ovr15), targets, &fallback);
    EXPECT_TRUE(fallback.replaced.empty()) << fallback.report();
    const WeightTrack w = viseme_weights(visemes, targets, 30);
    const std::vector<double> opening = mouth_openings(m, w);
    for (const TimedUnit& u : phones.units) {
      if (u.label != "P" && u.label != "B" && u.label != "M") continue;
      ++closures;
      const test::FrameRange phone = test::frames_between(w, u.start_s - 1 / w.fps, u.end_s + 1 / w.fps);
      const test::FrameRange around = test::frames_between(w, u.start_s - 0.1, u.end_s + 0.1);
      const double closed = smallest(opening, phone), open = largest(opening, around);
      const std::string where = id + " " + u.label + " at " + std::to_string(u.start_s) + " s";
      EXPECT_LE(closed, smallest(opening, around)) << where;
      EXPECT_LE(closed, closed_bound) << where;
      EXPECT_GE(open, closed + 0.003) << where;
      most_closed = std::max(most_closed, closed);
      least_open = std::min(least_open, open);
    }
  }
  EXPECT_EQ(closures, 29);
  std::printf("%d closures: inner-lip gap at the closure at most %.2f mm (viseme_PP's own %.2f mm, bound %.2f mm), "
              "at least %.2f mm open within 100 ms\n",
              closures, most_closed * 1e3, target_gap(m, "viseme_PP") * 1e3, closed_bound * 1e3, least_open * 1e3);
}

}  // namespace
}  // namespace facecap::lipsync
