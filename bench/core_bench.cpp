// Camera-model throughput: every later stage (rendering, triangulation, calibration) calls these
// per pixel or per corner.
#include <benchmark/benchmark.h>

#include "facecap/core/camera_model.h"

namespace {

const facecap::CameraModel kLens(1280, 1024, {2400, 2400, 639.5, 511.5, -0.12, 0.18, 2e-4, -1e-4, -0.02});

void BM_Project(benchmark::State& state) {
  Eigen::Vector3d p(0.05, -0.03, 0.7);
  for (auto _ : state) {
    p.x() += 1e-9;
    benchmark::DoNotOptimize(kLens.project(p));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Project);

void BM_Unproject(benchmark::State& state) {
  Eigen::Vector2d pixel(1100.25, 900.75);
  for (auto _ : state) {
    pixel.x() += 1e-9;
    benchmark::DoNotOptimize(kLens.unproject(pixel));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Unproject);

// A whole 1280x1024 undistortion map, the per-pixel rays a triangulator needs.
void BM_UnprojectWholeImage(benchmark::State& state) {
  for (auto _ : state) {
    double sum = 0;
    for (int v = 0; v < kLens.height(); ++v)
      for (int u = 0; u < kLens.width(); ++u) sum += kLens.unproject({double(u), double(v)})->x();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * kLens.width() * kLens.height());
}
BENCHMARK(BM_UnprojectWholeImage)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
