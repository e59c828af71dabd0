// The virtual rig's speed: one 1280x1024 photo, one full 42-frame scan at 1280x1024 (of the face
// and of a calibration board: the board pose is what `facecap sim calib` renders twelve times),
// and a whole default session (27 takes with scans, 12 calibration poses) at 320x256. Figures only.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "facecap/sim/recordings.h"
#include "facecap/sim/virtual_rig.h"

namespace {
using namespace facecap::sim;

SimOptions options(int w, int h) {
  SimOptions o;
  o.rig.set_camera_size(w, h);
  return o;
}

void BM_PhotoFrame1280(benchmark::State& state) {
  VirtualRig rig(options(1280, 1024));
  const Subject& s = rig.subject();
  const Surface surface = s.surface(s.face("brow_raise"), rig.head_pose(0, false));
  std::uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(rig.photo(surface, seed++));
}
BENCHMARK(BM_PhotoFrame1280)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_Scan42Frames1280(benchmark::State& state) {
  VirtualRig rig(options(1280, 1024));
  const Subject& s = rig.subject();
  const Surface surface = s.surface(s.face("neutral"), rig.head_pose(0, true));
  std::uint64_t seed = 1;
  for (auto _ : state) benchmark::DoNotOptimize(rig.scan(surface, seed++, nullptr));
}
BENCHMARK(BM_Scan42Frames1280)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_BoardPose1280(benchmark::State& state) {
  VirtualRig rig(options(1280, 1024));
  const Surface board = rig.board_surface(rig.board_poses().at(1), 0.0005);
  std::uint64_t seed = 1;
  for (auto _ : state) {
    benchmark::DoNotOptimize(rig.photo(board, seed));
    benchmark::DoNotOptimize(rig.scan(board, seed++, nullptr, 0.45));
  }
}
BENCHMARK(BM_BoardPose1280)->Unit(benchmark::kMillisecond)->Iterations(2)->UseRealTime();

void BM_Session320(benchmark::State& state) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "facecap_sim_bench_session";
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    VirtualRig rig(options(320, 256));
    state.ResumeTiming();
    benchmark::DoNotOptimize(record_session(rig, dir));
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_Session320)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
