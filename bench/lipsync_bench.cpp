// The talking face's speed: frames blended (geometry and rgb texture) and rendered at 512x512 on
// one core (goal: at least 60 per second, so that a video renders faster than it plays), with and
// without supersampling, on two models: the one `facecap speak` renders, a model `facecap build`
// made (the standard wireframe and its parts; the directory named by FACECAP_BENCH_MODEL, which
// bench/lipsync_frames.sh builds from a virtual-rig session), and the virtual rig's ground-truth
// model, whose scan mesh (about 70,000 triangles, scalp and shoulders included) is five times
// denser than the wireframe: the worst case. And the H.264 encoding of such frames.
// The weights cross-fade from one viseme to the next every frame, as coarticulated speech does, so
// no frame repeats the one before (talking_face.h reuses the texture of a repeated frame).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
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

// Frames per second of `model` rendered with supersampling k, on one thread.
void measure_frames(benchmark::State& state, const blend::Model& model, int k) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  lipsync::FaceFrameOptions options;
  options.render.supersample = k;
  lipsync::TalkingFaceRenderer renderer(model, options);
  int f = 0;
  for (auto _ : state) {
    const cv::Mat frame = renderer.render(speech_weights(model, f++));
    benchmark::DoNotOptimize(frame.data);
  }
  state.counters["frames_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  cv::setNumThreads(threads);
}

// Arguments: the truth model's texture size, the renderer's supersampling (2, the default, anti-aliases).
void BM_TruthModelFrame(benchmark::State& state) {
  measure_frames(state, test::cached_truth_model(static_cast<int>(state.range(0))), static_cast<int>(state.range(1)));
}
BENCHMARK(BM_TruthModelFrame)->Args({256, 2})->Args({1024, 2})->Args({1024, 1})->Unit(benchmark::kMillisecond)->UseRealTime();

// The built model of FACECAP_BENCH_MODEL, read once; skipped (with the reason) without it.
const blend::Model* built_model() {
  static const std::unique_ptr<blend::Model> model = []() -> std::unique_ptr<blend::Model> {
    const char* dir = std::getenv("FACECAP_BENCH_MODEL");
    if (!dir || !*dir) return nullptr;
    return std::make_unique<blend::Model>(blend::read_model_dir(dir));
  }();
  return model.get();
}

// Argument: the renderer's supersampling.
void BM_BuiltModelFrame(benchmark::State& state) {
  if (!built_model()) {
    state.SkipWithError("FACECAP_BENCH_MODEL names no model directory (bench/lipsync_frames.sh builds one)");
    return;
  }
  measure_frames(state, *built_model(), static_cast<int>(state.range(0)));
}
BENCHMARK(BM_BuiltModelFrame)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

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
