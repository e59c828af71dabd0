// The speech video (speech_video.h) as a player sees it: ffprobe reads an H.264 stream of the
// right size, frame count and length, with an AAC stream of the audio's length beside it; frames
// extracted by ffmpeg show the rendered face (compared with the renderer's own frame) and move
// with the weights.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "facecap/blend/model.h"
#include "facecap/core/error.h"
#include "facecap/lipsync/model_weights.h"
#include "facecap/lipsync/speech_video.h"
#include "facecap/lipsync/talking_face.h"
#include "ffmpeg_tools.h"
#include "hand_made_tracks.h"
#include "test_support.h"
#include "truth_model_cache.h"

namespace facecap::lipsync {
namespace {
namespace fs = std::filesystem;

// 320x256 suffices to see the mouth move; the ground-truth model at the tests' small texture size.
VideoOptions small_video() {
  VideoOptions o;
  o.width = 320;
  o.height = 256;
  return o;
}

Audio tone(double seconds, int rate = 16000) {
  Audio a;
  a.sample_rate = rate;
  for (int i = 0; i < static_cast<int>(std::lround(seconds * rate)); ++i)
    a.samples.push_back(static_cast<std::int16_t>(6000 * std::sin(2 * 3.14159265 * 220.0 * i / rate)));
  return a;
}

// The mean over `mask`'s pixels of the absolute level difference, summed over the channels.
double mean_level_difference(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  const cv::Scalar m = cv::mean(d, mask);
  return m[0] + m[1] + m[2];
}

TEST(SpeechVideo, FfprobeSeesH264AndAacOfTheAudiosLength) {
  const blend::Model& model = test::cached_truth_model(test::kSmallTextureSize);
  test::ScratchDir dir("speech-video");
  const WeightTrack track = test::speech_like_track(30, 1.0);
  const Audio audio = tone(1.0);
  VideoSummary summary;
  write_speech_video(dir / "speech.mp4", model, track, &audio, small_video(), &summary);
  EXPECT_EQ(summary.frames, 30);

  const nlohmann::json streams = test::probe_streams(dir / "speech.mp4");
  const nlohmann::json video = test::stream_of(streams, "video"), sound = test::stream_of(streams, "audio");
  ASSERT_FALSE(video.is_null()) << streams.dump();
  ASSERT_FALSE(sound.is_null()) << streams.dump();
  EXPECT_EQ(video.value("codec_name", ""), "h264");
  EXPECT_EQ(video.value("width", 0), 320);
  EXPECT_EQ(video.value("height", 0), 256);
  EXPECT_EQ(std::stoi(video.value("nb_read_frames", "0")), 30);
  EXPECT_EQ(sound.value("codec_name", ""), "aac");
  EXPECT_EQ(sound.value("sample_rate", ""), "16000");
  // The bound: video and audio within one frame (1/30 s) of the audio's length.
  const double frame_s = 1.0 / 30;
  std::cout << "ffprobe: video " << video.value("duration", "?") << " s, audio " << sound.value("duration", "?") << " s, for "
            << audio.duration_s() << " s of audio\n";
  EXPECT_NEAR(test::duration_of(video), audio.duration_s(), frame_s);
  EXPECT_NEAR(test::duration_of(sound), audio.duration_s(), frame_s);
}

// AAC has a fixed list of rates (8 to 96 kHz in steps); audio at another rate is resampled to 48 kHz
// and keeps its length.
TEST(SpeechVideo, AudioAtARateAacLacksIsResampledAndKeepsItsLength) {
  const blend::Model& model = test::cached_truth_model(test::kSmallTextureSize);
  test::ScratchDir dir("speech-video-rate");
  const Audio audio = tone(0.5, 11000);
  write_speech_video(dir / "odd.mp4", model, test::speech_like_track(30, 0.5), &audio, small_video());
  const nlohmann::json sound = test::stream_of(test::probe_streams(dir / "odd.mp4"), "audio");
  ASSERT_FALSE(sound.is_null());
  EXPECT_EQ(sound.value("sample_rate", ""), "48000");
  EXPECT_NEAR(test::duration_of(sound), 0.5, 1.0 / 30);
}

TEST(SpeechVideo, DecodedFramesShowTheRenderedFaceAndTheMouthMoving) {
  const blend::Model& model = test::cached_truth_model(test::kSmallTextureSize);
  test::ScratchDir dir("speech-video-frames");
  const WeightTrack track = test::speech_like_track(30, 1.0);
  const VideoOptions options = small_video();
  write_speech_video(dir / "silent.mp4", model, track, nullptr, options);
  const nlohmann::json streams = test::probe_streams(dir / "silent.mp4");
  EXPECT_TRUE(test::stream_of(streams, "audio").is_null()) << "a video without audio has an audio stream";

  const int open_frame = static_cast<int>(std::lround(test::kSpeechPeakOpen_s * 30));
  const cv::Mat rest = test::extract_frame(dir / "silent.mp4", 0, dir / "rest.png");
  const cv::Mat open = test::extract_frame(dir / "silent.mp4", open_frame, dir / "open.png");
  ASSERT_FALSE(rest.empty());
  ASSERT_FALSE(open.empty());

  // The decoded frame is the renderer's frame through H.264 at crf 18 and 4:2:0 chroma: over the
  // whole frame within 30 dB PSNR (docs/accuracy.md, "Speech video"), and where the mouth moves
  // (the renderer's frames at rest and open differ by more than 24 levels) at least three times
  // nearer the open frame than the one at rest.
  TalkingFaceRenderer renderer(model, FaceFrameOptions{options.width, options.height, options.texture, options.render});
  const ModelWeights weights(track, model, "test");
  const cv::Mat rendered_open = renderer.render(weights.frame(open_frame));
  const cv::Mat rendered_rest = renderer.render(weights.frame(0));
  const double psnr = cv::PSNR(open, rendered_open);
  cv::Mat mouth;
  cv::absdiff(rendered_open, rendered_rest, mouth);
  cv::cvtColor(mouth, mouth, cv::COLOR_BGR2GRAY);
  mouth = mouth > 24;
  ASSERT_GT(cv::countNonZero(mouth), 200) << "the rendered mouth does not open";
  const double to_open = mean_level_difference(open, rendered_open, mouth);
  const double to_rest = mean_level_difference(open, rendered_rest, mouth);
  std::cout << "decoded frame " << open_frame << " against the rendered one: " << psnr << " dB PSNR; in the mouth "
            << to_open << " levels from it, " << to_rest << " from the face at rest\n";
  EXPECT_GT(psnr, 30.0);
  EXPECT_LT(3 * to_open, to_rest);
  // The face fills the middle of the frame (the background is a flat grey).
  cv::Mat background(open.size(), CV_8UC3, options.render.background);
  cv::Mat differs;
  cv::absdiff(open, background, differs);
  cv::cvtColor(differs, differs, cv::COLOR_BGR2GRAY);
  const cv::Rect middle(open.cols / 4, open.rows / 4, open.cols / 2, open.rows / 2);
  EXPECT_GT(cv::countNonZero(differs(middle) > 12), 0.8 * middle.area());
  // The open mouth changes the lower half of the face, and nothing moves far from it.
  cv::Mat motion;
  cv::absdiff(open, rest, motion);
  cv::cvtColor(motion, motion, cv::COLOR_BGR2GRAY);
  const int moved = cv::countNonZero(motion > 24);
  EXPECT_GT(moved, 200) << "the mouth does not open between frame 0 and frame " << open_frame;
  const cv::Rect top(0, 0, open.cols, open.rows / 3);
  EXPECT_LT(cv::countNonZero(motion(top) > 24), moved / 20) << "the top of the head moves with a viseme";
}

TEST(SpeechVideo, BadTracksAndOptionsAreRefusedNamingTheFile) {
  const blend::Model& model = test::cached_truth_model(test::kSmallTextureSize);
  test::ScratchDir dir("speech-video-errors");
  const fs::path out = dir / "bad.mp4";
  WeightTrack track = test::speech_like_track(30, 1.0);
  VideoOptions odd = small_video();
  odd.width = 321;
  EXPECT_EQ(test::thrown_kind([&] { write_speech_video(out, model, track, nullptr, odd); }), ErrorKind::usage);
  const Audio longer = tone(2.0);
  EXPECT_EQ(test::thrown_kind([&] { write_speech_video(out, model, track, &longer, small_video()); }), ErrorKind::inconsistent);
  WeightTrack unknown = track;
  unknown.targets[0] = "viseme_XX";
  EXPECT_EQ(test::thrown_kind([&] { write_speech_video(out, model, unknown, nullptr, small_video()); }), ErrorKind::inconsistent);
  WeightTrack too_heavy = track;
  too_heavy.frames[3][1] = 1.5f;
  try {
    write_speech_video(out, model, too_heavy, nullptr, small_video());
    ADD_FAILURE() << "a weight of 1.5 was rendered";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::malformed);
    EXPECT_NE(std::string(e.what()).find("bad.mp4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frame 3"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out)) << "a refused video left a file";
}

}  // namespace
}  // namespace facecap::lipsync
