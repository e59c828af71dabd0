// Frames per second and host copies per frame through aravis:// over real GigE Vision on
// 127.0.0.1: an in-process FakeGigeServer (ArvGvFakeCamera) sends, the Aravis backend receives.
// The fake camera paces itself at the requested rate, so fps shows whether the receive path keeps
// up (fps = rate, no incomplete frames) and copies/frame shows what the backend costs per frame.
// BM_SimRigOverGige serves the virtual rig's range camera (sim/gige_source.h) instead of a fixed
// image, triggered per frame as a scan does: there fps is what a scan through aravis:// gets, the
// sim's rendering on the server side included.
#include <benchmark/benchmark.h>

#include <chrono>

#include "facecap/core/error.h"
#include "facecap/devices/aravis.h"
#include "facecap/devices/fake_gige_server.h"
#include "facecap/devices/paired_range_finder.h"
#include "facecap/sim/gige_source.h"

namespace {

using namespace facecap::devices;

// The fake camera at `uri` opened through facecap's Aravis backend with jumbo packets, or null when
// discovery never lists it (it answers discovery a moment after it starts).
std::unique_ptr<Camera> open_listed_camera(const std::string& uri) {
  auto backend = make_aravis_backend();
  std::unique_ptr<Camera> camera;
  for (int attempt = 0; attempt < 10 && !camera; ++attempt) {
    for (const auto& d : backend->enumerate())
      if (d.uri == uri) camera = backend->open_camera(parse_device_uri(d.uri + "?packet_size=8000"));
  }
  return camera;
}

// What `serve` starts, or null with the benchmark skipped for the reason it could not start (no
// loopback interface, the GVCP port taken).
template <typename Serve>
auto served_or_skipped(benchmark::State& state, Serve&& serve) -> decltype(serve()) {
  try {
    return serve();
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return nullptr;
  }
}

// open_listed_camera, or null with the benchmark skipped for `why_not` when it was never listed.
std::unique_ptr<Camera> listed_or_skipped(benchmark::State& state, const std::string& uri, const char* why_not) {
  std::unique_ptr<Camera> camera = open_listed_camera(uri);
  if (!camera) state.SkipWithError(why_not);
  return camera;
}

// The receive path's figures between two snapshots of the stream; returns the frames delivered.
double report_stream(benchmark::State& state, const StreamStats& before, const StreamStats& after) {
  const double frames = static_cast<double>(after.frames_delivered - before.frames_delivered);
  state.counters["fps"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["copies_per_frame"] = static_cast<double>(after.image_copies - before.image_copies) / frames;
  state.counters["incomplete"] = static_cast<double>(after.frames_incomplete - before.frames_incomplete);
  return frames;
}

void BM_AravisLoopback(benchmark::State& state) {
  FakeGigeOptions options;
  options.serial = "FCBENCH";
  options.width = static_cast<int>(state.range(0));
  options.height = static_cast<int>(state.range(1));
  options.frame_rate_hz = static_cast<double>(state.range(2));
  cv::Mat image(options.height, options.width, CV_8UC1);
  cv::randu(image, 0, 255);
  const auto server = served_or_skipped(
      state, [&] { return std::make_unique<FakeGigeServer>(options, [&](const FakeGigeRequest&) { return image; }); });
  if (!server) return;
  std::unique_ptr<Camera> camera = listed_or_skipped(state, server->uri(), "the fake camera was never listed");
  if (!camera) return;
  camera->start(8);
  camera->next_frame(std::chrono::milliseconds(3000));  // the first frame includes stream set-up
  const StreamStats before = camera->stream_stats();
  for (auto _ : state) benchmark::DoNotOptimize(camera->next_frame(std::chrono::milliseconds(3000)));
  const StreamStats after = camera->stream_stats();
  camera->stop();
  const double frames = report_stream(state, before, after);
  state.counters["MB_per_s"] = benchmark::Counter(frames * options.width * options.height / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AravisLoopback)
    ->Args({640, 480, 200})
    ->Args({640, 480, 1000})
    ->Args({1280, 1024, 100})
    ->Iterations(200)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_SimRigOverGige(benchmark::State& state) {
  const std::string uri = "sim://rig?target=plane&size=" + std::to_string(state.range(0)) + "x" +
                          std::to_string(state.range(1));
  FakeGigeOptions options;
  options.serial = "FCBENCHSIM";
  options.frame_rate_hz = 200;  // how often the fake camera looks for a software trigger
  const auto served = served_or_skipped(state, [&] {
    return std::make_unique<facecap::sim::GigeServedRig>(uri, facecap::sim::ServedCamera::range, options);
  });
  if (!served) return;
  std::unique_ptr<Camera> camera = listed_or_skipped(state, served->camera_uri(), "the sim-fed camera was never listed");
  if (!camera) return;
  auto rf = pair_range_finder(std::move(camera), served->projector());
  const ProjectorInfo p = rf.projector->info();
  const cv::Mat white(p.height, p.width, CV_8UC1, cv::Scalar(255));
  rf.camera->set_trigger(TriggerSource::software);
  rf.camera->start(4);
  const StreamStats before = rf.camera->stream_stats();
  int index = 0;
  double retriggers = 0;
  for (auto _ : state) {
    rf.projector->show(white, index++);
    // A frame that loses a packet is dropped (the fake camera does not resend): trigger again,
    // as a scan would have to, and count it.
    for (int attempt = 0;; ++attempt) {
      rf.camera->trigger_software();
      try {
        benchmark::DoNotOptimize(rf.camera->next_frame(std::chrono::milliseconds(2000)));
        break;
      } catch (const facecap::Error& e) {
        if (e.kind() != facecap::ErrorKind::timeout || attempt == 2) {
          state.SkipWithError(e.what());
          rf.camera->stop();
          return;
        }
        ++retriggers;
      }
    }
  }
  const StreamStats after = rf.camera->stream_stats();
  rf.camera->stop();
  report_stream(state, before, after);
  state.counters["retriggers"] = retriggers;
}
BENCHMARK(BM_SimRigOverGige)->Args({320, 256})->Args({640, 512})->Iterations(40)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
