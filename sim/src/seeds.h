#pragma once
// The virtual rig's seed streams, so that no two images share their noise (internal to sim/).

#include <cstdint>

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
  kPhotoFrames = 12
};

inline std::uint64_t seed_for(std::uint64_t seed, SeedStream stream, std::uint64_t index) {
  return mix_seed(mix_seed(seed, stream), index);
}

}  // namespace facecap::sim
