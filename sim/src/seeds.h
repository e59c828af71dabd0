#pragma once
// The virtual rig's seed streams, so that no two images share their noise (internal to sim/).

#include <cstdint>
#include <string>

#include "facecap/sim/sensor.h"

namespace facecap::sim {

// kRangeFrames and kPhotoFrames: the devices' own streams, frame by frame (world.h).
enum SeedStream : std::uint64_t {
  kPhoto = 1,
  kScan = 2,
  kPose = 3,
  kBoardPhoto = 4,
  kBoardScan = 5,
  kPlane = 6,
  kRangeFrames = 11,
  kPhotoFrames = 12,
  kTakePhoto = 13,
  kTakeScan = 14
};

inline std::uint64_t seed_for(std::uint64_t seed, SeedStream stream, std::uint64_t index) {
  return mix_seed(mix_seed(seed, stream), index);
}

// A take attempt's place among the seeds: the take's name (FNV-1a, stable on every platform, so
// that plans beyond the default take list seed their takes apart) mixed with the attempt number.
inline std::uint64_t take_attempt_index(const std::string& take, int attempt) {
  std::uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : take) h = (h ^ c) * 1099511628211ull;
  return mix_seed(h, static_cast<std::uint64_t>(attempt));
}

}  // namespace facecap::sim
