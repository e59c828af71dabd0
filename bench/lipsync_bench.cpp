// The talking face's speed: frames blended (geometry and rgb texture) and rendered at 512x512 on
// one core (goal: at least 60 per second, so that a video renders faster than it plays), on the
// virtual rig's ground-truth model at two texture sizes, with and without supersampling; and the
// H.264 encoding of such frames.
// The weights cross-fade from one viseme to the next every frame, as coarticulated speech does, so
// no frame repeats the one before (talking_face.h reuses the texture of a repeated frame).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "facecap/blend/expressions.h"
#include "facecap/blend/model.h"
#include "facecap/lipsync/mp4_writer.h"
#include "facecap/lipsync/talking_face.h"
#include "truth_model_cache.h"

namespace {
using namespace facecap;

// Frame f of a speech-like sequence: viseme k fading into viseme k + 1 over ten frames.
std::vector<float> speech_weights(const blend::Model& model, int f) {
  std::vector<float> w(model.targets.size(), 0.0f);
  const auto visemes = blend::visemes();
  const int step = f / 10;
  const float share = static_cast<float>(f % 10) / 10.0f;
  const int from = model.find(visemes[static_cast<std::size_t>(step) % visemes.size()].name);
  const int to = model.find(visemes[static_cast<std::size_t>(step + 1) % visemes.size()].name);
  if (from >= 0) w[static_cast<std::size_t>(from)] += 1.0f - share;
  if (to >= 0) w[static_cast<std::size_t>(to)] += share;
  return w;
}

void BM_TalkingFaceFrame(benchmark::State& state) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const blend::Model& model = test::cached_truth_model(static_cast<int>(state.range(0)));
  lipsync::FaceFrameOptions options;
  options.render.supersample = static_cast<int>(state.range(1));
  lipsync::TalkingFaceRenderer renderer(model, options);
  int f = 0;
  for (auto _ : state) {
    const cv::Mat frame = renderer.render(speech_weights(model, f++));
    benchmark::DoNotOptimize(frame.data);
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  cv::setNumThreads(threads);
}
// Arguments: the model's texture size, the renderer's supersampling (2, the default, anti-aliases).
BENCHMARK(BM_TalkingFaceFrame)->Args({256, 2})->Args({1024, 2})->Args({1024, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

// libx264 (preset medium, crf 18) on its own threads, as write_speech_video runs it.
void BM_EncodeH264Frame(benchmark::State& state) {
  const blend::Model& model = test::cached_truth_model(256);
  lipsync::TalkingFaceRenderer renderer(model, lipsync::FaceFrameOptions{});
  std::vector<cv::Mat> frames;
  for (int f = 0; f < 30; ++f) frames.push_back(renderer.render(speech_weights(model, f)));
  const auto path = std::filesystem::temp_directory_path() / "facecap-bench-speech.mp4";
  {
    lipsync::Mp4Writer writer(path, lipsync::Mp4Settings{}, nullptr);
    std::size_t f = 0;
    for (auto _ : state) writer.add_frame(frames[f++ % frames.size()]);
    writer.finish();
  }
  std::filesystem::remove(path);
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EncodeH264Frame)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
