// Speech's speed (lipsync/speech_synthesis.h, speech_alignment.h): espeak-ng speaking a sentence,
// and pocketsphinx aligning that speech with its transcript and finding its phones from the sound
// alone. `audio_s` is seconds of speech handled per second of CPU time: above 1 is faster than
// real time on one core.
// Figures only.
#include <benchmark/benchmark.h>

#include "facecap/lipsync/speech_alignment.h"
#include "facecap/lipsync/speech_synthesis.h"

namespace {
using namespace facecap::lipsync;

const std::string kSentence = "He might even have been made amiable himself, had he married a more amiable woman.";

const SpokenText& spoken() {
  static const SpokenText s = speak_text(kSentence, "en");
  return s;
}

void count_audio(benchmark::State& state) {
  state.counters["audio_s"] = benchmark::Counter(spoken().audio.duration_s(), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_SpeakSentence(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(speak_text(kSentence, "en"));
  count_audio(state);
}
BENCHMARK(BM_SpeakSentence)->Unit(benchmark::kMillisecond);

void BM_AlignWithTranscript(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(align_audio(spoken().audio, kSentence));
  count_audio(state);
}
BENCHMARK(BM_AlignWithTranscript)->Unit(benchmark::kMillisecond);

void BM_PhonesFromAudioAlone(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(align_audio(spoken().audio, std::nullopt));
  count_audio(state);
}
BENCHMARK(BM_PhonesFromAudioAlone)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
