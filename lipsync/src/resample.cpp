#include "facecap/lipsync/resample.h"

#include <samplerate.h>

#include <cmath>

#include "facecap/core/error.h"

namespace facecap::lipsync {

Audio resample(const Audio& audio, int sample_rate) {
  if (audio.sample_rate <= 0 || sample_rate <= 0)
    throw Error(ErrorKind::malformed, "audio", "a sample rate must be positive (" + std::to_string(audio.sample_rate) +
                                                   " Hz to " + std::to_string(sample_rate) + " Hz)");
  if (audio.sample_rate == sample_rate || audio.samples.empty()) return {sample_rate, audio.samples};
  const double ratio = double(sample_rate) / audio.sample_rate;
  std::vector<float> in(audio.samples.size());
  src_short_to_float_array(audio.samples.data(), in.data(), int(in.size()));
  const auto out_count = static_cast<std::size_t>(std::lround(double(in.size()) * ratio));
  std::vector<float> out(out_count + 1);
  SRC_DATA data{};
  data.data_in = in.data();
  data.input_frames = long(in.size());
  data.data_out = out.data();
  data.output_frames = long(out.size());
  data.src_ratio = ratio;
  if (const int status = src_simple(&data, SRC_SINC_MEDIUM_QUALITY, 1); status != 0)
    throw Error(ErrorKind::internal, "libsamplerate", src_strerror(status));
  // The converter's filter delay may leave the last samples unwritten: pad with silence to the length.
  out.resize(out_count, 0.0f);
  for (std::size_t i = std::size_t(data.output_frames_gen); i < out.size(); ++i) out[i] = 0.0f;
  Audio result{sample_rate, std::vector<std::int16_t>(out.size())};
  src_float_to_short_array(out.data(), result.samples.data(), int(out.size()));
  return result;
}

}  // namespace facecap::lipsync
