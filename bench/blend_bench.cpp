// Blending speed: the diff rule over eleven weighted base faces at 1024x1024 and
// 2048x2048 RGB8 against (a) the naive OpenCV version a user would write and (b) the memory bound,
// the time to read the twelve textures once; plus geometry blending of the virtual rig's whole
// ground-truth model (its base faces and visemes).
// The ratios are printed at the end of the run. Goal: >= 5x faster than naive, within 2x of the
// memory bound.
#include <benchmark/benchmark.h>

#include <iomanip>
#include <iostream>
#include <map>
#include <opencv2/core/hal/intrin.hpp>
#include <random>

#include "facecap/blend/geometry.h"
#include "facecap/blend/model.h"
#include "facecap/blend/texture.h"
#include "truth_model_cache.h"

namespace {
using namespace facecap::blend;

struct Textures {
  cv::Mat neutral;
  std::vector<cv::Mat> faces;
  std::vector<float> weights;
};

// Twelve textures of one size with content (noise), eleven non-zero weights.
const Textures& textures(int size) {
  static std::map<int, Textures> cache;
  auto it = cache.find(size);
  if (it != cache.end()) return it->second;
  Textures t;
  cv::RNG rng(size);
  t.neutral.create(size, size, CV_8UC3);
  rng.fill(t.neutral, cv::RNG::UNIFORM, 0, 256);
  for (int i = 0; i < 11; ++i) {
    cv::Mat f(size, size, CV_8UC3);
    rng.fill(f, cv::RNG::UNIFORM, 0, 256);
    t.faces.push_back(f);
    t.weights.push_back(0.05f + 0.08f * static_cast<float>(i));
  }
  return cache.emplace(size, std::move(t)).first->second;
}

void BM_DiffRule(benchmark::State& state) {
  const Textures& t = textures(static_cast<int>(state.range(0)));
  TextureBlendOptions o;
  o.method = TextureMethod::diff;
  cv::Mat out;
  for (auto _ : state) {
    blend_texture_rule(t.neutral, t.faces, t.weights, o, &out);
    benchmark::DoNotOptimize(out.data);
  }
  state.SetBytesProcessed(state.iterations() * 12 * static_cast<int64_t>(t.neutral.total() * 3));
}
BENCHMARK(BM_DiffRule)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DiffRuleOneThread(benchmark::State& state) {
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const Textures& t = textures(static_cast<int>(state.range(0)));
  TextureBlendOptions o;
  cv::Mat out;
  for (auto _ : state) {
    blend_texture_rule(t.neutral, t.faces, t.weights, o, &out);
    benchmark::DoNotOptimize(out.data);
  }
  cv::setNumThreads(threads);
}
BENCHMARK(BM_DiffRuleOneThread)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime();

// What a user would write: float images, convertTo and addWeighted once per base face.
void BM_NaiveOpenCv(benchmark::State& state) {
  const Textures& t = textures(static_cast<int>(state.range(0)));
  float sum = 0;
  for (float w : t.weights) sum += w;
  cv::Mat acc, f, out;
  for (auto _ : state) {
    t.neutral.convertTo(acc, CV_32F, 1.0 - sum);  // (1 - sum R_i) r_n
    for (std::size_t i = 0; i < t.faces.size(); ++i) {
      t.faces[i].convertTo(f, CV_32F);
      cv::addWeighted(acc, 1.0, f, t.weights[i], 0.0, acc);  // + R_i r_i
    }
    acc.convertTo(out, CV_8U);
    benchmark::DoNotOptimize(out.data);
  }
}
BENCHMARK(BM_NaiveOpenCv)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// The memory bound: every byte of the twelve textures read once, on all cores, in vector loads.
void BM_ReadTwelveTextures(benchmark::State& state) {
  const Textures& t = textures(static_cast<int>(state.range(0)));
  std::vector<const cv::Mat*> all{&t.neutral};
  for (const cv::Mat& f : t.faces) all.push_back(&f);
  const int rows = t.neutral.rows, len = t.neutral.cols * 3;
  for (auto _ : state) {
    std::atomic<unsigned> sink{0};
    cv::parallel_for_(cv::Range(0, (rows + 15) / 16), [&](const cv::Range& r) {
      cv::v_uint8 acc = cv::vx_setzero_u8();
      for (int s = r.start; s < r.end; ++s)
        for (int y = s * 16; y < std::min(rows, s * 16 + 16); ++y)
          for (const cv::Mat* m : all) {
            const uchar* p = m->ptr<uchar>(y);
            for (int x = 0; x + cv::v_uint8::nlanes <= len; x += cv::v_uint8::nlanes) acc = acc | cv::vx_load(p + x);
          }
      sink += cv::v_reduce_max(acc);
    });
    benchmark::DoNotOptimize(sink.load());
  }
  state.SetBytesProcessed(state.iterations() * 12 * static_cast<int64_t>(t.neutral.total() * 3));
}
BENCHMARK(BM_ReadTwelveTextures)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// Geometry blending does not read the textures: the smallest the model builds.
const Model& head() { return facecap::test::cached_truth_model(64); }

void BM_GeometryPositions(benchmark::State& state) {
  const GeometryBlender blender(head());
  const std::vector<float> w(head().targets.size(), 0.5f);  // every base face and viseme non-zero
  Eigen::Matrix3Xf out;
  for (auto _ : state) {
    blender.blend_positions(w, &out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["vertices"] = static_cast<double>(out.cols());
  state.counters["targets"] = static_cast<double>(w.size());
}
BENCHMARK(BM_GeometryPositions)->Unit(benchmark::kMicrosecond);

void BM_GeometryWithNormals(benchmark::State& state) {
  const GeometryBlender blender(head());
  const std::vector<float> w(head().targets.size(), 0.5f);
  Mesh out;
  for (auto _ : state) {
    blender.blend(w, &out);
    benchmark::DoNotOptimize(out.normals.data());
  }
}
BENCHMARK(BM_GeometryWithNormals)->Unit(benchmark::kMicrosecond);

// Collects real times per benchmark name to print the ratios the issue asks for.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs)
      if (r.run_type == Run::RT_Iteration) times_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  void print_ratios() const {
    std::cout << std::fixed << std::setprecision(2);
    for (const char* size : {"1024", "2048"}) {
      const auto get = [&](const std::string& name) {
        const auto it = times_.find(name + "/" + size + "/real_time");
        return it == times_.end() ? 0.0 : it->second;
      };
      const double diff = get("BM_DiffRule"), naive = get("BM_NaiveOpenCv"), bound = get("BM_ReadTwelveTextures");
      if (diff <= 0 || naive <= 0 || bound <= 0) continue;
      std::cout << size << "x" << size << " diff rule, 11 weights: " << diff << " ms; naive OpenCV " << naive << " ms ("
                << naive / diff << "x slower; goal >= 5x); reading the 12 textures " << bound << " ms (diff is " << diff / bound
                << "x the memory bound; goal <= 2x)\n";
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
