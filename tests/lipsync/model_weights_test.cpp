// A weight track in a model's terms (model_weights.h): targets matched by name whatever their
// order, the others at 0, and the weights between frames linear, held past the ends.
#include <gtest/gtest.h>

#include "facecap/blend/model.h"
#include "facecap/lipsync/model_weights.h"
#include "hand_made_tracks.h"
#include "truth_model_cache.h"

namespace facecap::lipsync {
namespace {

TEST(ModelWeights, MatchesTargetsByNameAndInterpolatesBetweenFrames) {
  const blend::Model& model = test::cached_truth_model(test::kSmallTextureSize);
  const WeightTrack track = test::speech_like_track(30, 1.0);
  const ModelWeights weights(track, model, "test");
  const auto aa = static_cast<std::size_t>(model.find("viseme_aa")), pp = static_cast<std::size_t>(model.find("viseme_PP"));
  ASSERT_EQ(weights.frame_count(), track.frame_count());
  EXPECT_EQ(weights.frame(8)[aa], track.frames[8][1]);
  EXPECT_EQ(weights.frame(20)[pp], track.frames[20][0]);
  std::vector<float> at;
  weights.at_time(8.5 / 30, &at);
  ASSERT_EQ(at.size(), model.targets.size());
  EXPECT_FLOAT_EQ(at[aa], 0.5f * (track.frames[8][1] + track.frames[9][1]));
  float others = 0;
  for (std::size_t k = 0; k < at.size(); ++k)
    if (k != aa && k != pp) others += at[k];
  EXPECT_EQ(others, 0.0f);
  weights.at_time(-1.0, &at);
  EXPECT_EQ(at, weights.frame(0));
  weights.at_time(5.0, &at);
  EXPECT_EQ(at, weights.frame(weights.frame_count() - 1));
}

}  // namespace
}  // namespace facecap::lipsync
