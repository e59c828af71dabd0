#pragma once
// Speech audio as the lip-sync reads, synthesises and muxes it: mono 16-bit PCM.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace facecap::lipsync {

struct Audio {
  int sample_rate = 0;                // Hz
  std::vector<std::int16_t> samples;  // mono
  double duration_s() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0.0; }
};

// Reads a RIFF WAVE file of 8/16-bit PCM, mono or more channels (mixed down). Throws facecap::Error
// naming the file: file_not_found, malformed (not a WAVE file, a compressed or truncated one: "is
// not audio" with the byte offset).
Audio read_wav(const std::filesystem::path& path);
// Writes 16-bit mono PCM WAVE, atomically (core/file_io.h).
void write_wav(const std::filesystem::path& path, const Audio& audio);

}  // namespace facecap::lipsync
