// Decoding speed on the real procam-graycode capture_0 (1280x1024 camera, 42 frames, 1024x768
// projector): facecap's decoder, OpenCV's per-pixel GrayCodePattern::getProjPixel over the same
// frames, and the floor, merely reading the 42 frames' pixels once. Prints the ratios at the end.
// One thread for the comparisons (on one core, CPU time); the decoder on two
// threads (wall time, against the same read) shows what the rig's two cores give.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <cstring>
#include <iostream>
#include <map>
#include <set>
#include <opencv2/core/utility.hpp>

#include "facecap/structured_light/decode.h"
#include "facecap/structured_light/scan_frames.h"
#include "opencv_graycode_reference.h"

namespace sl = facecap::structured_light;

namespace {

const sl::ScanFrames& capture() {
  static const sl::ScanFrames scan = sl::read_scan_frames(
      std::filesystem::path(FACECAP_BENCH_SHARED_DATA) / "structured_light/procam-graycode/capture_0", cv::Size(1024, 768));
  return scan;
}

// Touches every byte of every frame once, as fast as it can (8 bytes a load, OpenCV frames are
// continuous): the least any decoder must do.
void BM_ReadFramesOnce(benchmark::State& state) {
  const auto& frames = capture().images;
  for (auto _ : state) {
    std::uint64_t total = 0;
    for (const cv::Mat& f : frames) {
      const std::size_t words = f.total() / 8;
      const std::uint8_t* p = f.data;
      std::uint64_t acc[4] = {0, 0, 0, 0};
      for (std::size_t i = 0; i + 4 <= words; i += 4)
        for (int k = 0; k < 4; ++k) {
          std::uint64_t v;
          std::memcpy(&v, p + (i + static_cast<std::size_t>(k)) * 8, 8);
          acc[k] += v;
        }
      total += acc[0] ^ acc[1] ^ acc[2] ^ acc[3];
    }
    benchmark::DoNotOptimize(total);
  }
  state.SetBytesProcessed(state.iterations() * static_cast<std::int64_t>(frames.size()) * frames[0].total());
}
BENCHMARK(BM_ReadFramesOnce)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_FacecapDecode(benchmark::State& state) {
  const auto& scan = capture();
  sl::Decoded d;  // reused, as a scanner decoding scan after scan does (the first call allocates)
  for (auto _ : state) {
    sl::decode_into(scan.sequence, scan.images, {}, d);
    benchmark::DoNotOptimize(d.column.data);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scan.images[0].total()));
}
BENCHMARK(BM_FacecapDecode)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// Diagnostic: the same on a 1280x64 crop whose 42 frames (3.4 MB) stay in the cache, scaled to the
// whole frame's rows: what the decoder costs without waiting for memory.
void BM_FacecapDecodeCached(benchmark::State& state) {
  const auto& scan = capture();
  std::vector<cv::Mat> crop;
  for (const cv::Mat& f : scan.images) crop.push_back(f.rowRange(480, 544).clone());
  sl::Decoded d;
  for (auto _ : state)
    for (int i = 0; i < 16; ++i) {
      sl::decode_into(scan.sequence, crop, {}, d);
      benchmark::DoNotOptimize(d.column.data);
    }
}
BENCHMARK(BM_FacecapDecodeCached)->Unit(benchmark::kMillisecond)->MinTime(1.0);

// The same on two threads (OpenCV's pool, bands of rows), timed by the wall clock.
void BM_FacecapDecodeTwoThreads(benchmark::State& state) {
  const auto& scan = capture();
  sl::Decoded d;
  cv::setNumThreads(2);
  for (auto _ : state) {
    sl::decode_into(scan.sequence, scan.images, {}, d);
    benchmark::DoNotOptimize(d.column.data);
  }
  cv::setNumThreads(1);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(scan.images[0].total()));
}
BENCHMARK(BM_FacecapDecodeTwoThreads)->Unit(benchmark::kMillisecond)->MinTime(1.0)->UseRealTime();

// OpenCV's own per-pixel decoding with the reference thresholds (black 40, white 5), every pixel:
// its shadow mask from white and black, then getProjPixel where lit.
void BM_OpenCvGetProjPixel(benchmark::State& state) {
  const auto& scan = capture();
  const facecap::test::OpenCvGrayCodeReference opencv(scan, cv::Size(1024, 768));
  const cv::Size camera = opencv.camera_size();
  for (auto _ : state) {
    long decoded = 0;
    for (int y = 0; y < camera.height; ++y)
      for (int x = 0; x < camera.width; ++x) decoded += opencv.projector_pixel(x, y).has_value();
    benchmark::DoNotOptimize(decoded);
  }
}
BENCHMARK(BM_OpenCvGetProjPixel)->Unit(benchmark::kMillisecond)->Iterations(1);

// Keeps each benchmark's CPU time per iteration, for the ratios printed after the table. CPU time,
// not wall time: the build machine is shared, and a loaded neighbour stretches wall time only. With
// --benchmark_repetitions=N the ratios use the medians of the N runs (a neighbour's burst then skews
// one run, not the result).
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> seconds, wall_seconds;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      const std::string& name = r.run_name.function_name;
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (median) medians_.insert(name);
      if ((r.run_type == Run::RT_Iteration && r.iterations > 0 && !medians_.count(name)) || median) {
        seconds[name] = r.GetAdjustedCPUTime() / 1e3;  // reported in ms
        wall_seconds[name] = r.GetAdjustedRealTime() / 1e3;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }

 private:
  std::set<std::string> medians_;
};

}  // namespace

int main(int argc, char** argv) {
  cv::setNumThreads(1);
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  const auto& s = reporter.seconds;
  const auto ours = s.find("BM_FacecapDecode"), cv = s.find("BM_OpenCvGetProjPixel"),
             read = s.find("BM_ReadFramesOnce");
  std::cout.precision(4);
  if (ours != s.end() && read != s.end())
    std::cout << "structured-light decode (CPU time, one thread): facecap " << ours->second * 1e3 << " ms, reading the 42 frames once "
              << read->second * 1e3 << " ms: " << ours->second / read->second << "x the read (goal <= 3x)\n";
  if (ours != s.end() && cv != s.end())
    std::cout << "structured-light decode: OpenCV getProjPixel " << cv->second * 1e3 << " ms: facecap is "
              << cv->second / ours->second << "x faster (goal >= 30x)\n";
  const auto two = reporter.wall_seconds.find("BM_FacecapDecodeTwoThreads");
  const auto read_wall = reporter.wall_seconds.find("BM_ReadFramesOnce");
  if (two != reporter.wall_seconds.end() && read_wall != reporter.wall_seconds.end())
    std::cout << "structured-light decode on two threads (wall time): facecap " << two->second * 1e3
              << " ms: " << two->second / read_wall->second << "x the one-thread read\n";
  benchmark::Shutdown();
  return 0;
}
