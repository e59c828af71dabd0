#pragma once
// A WeightTrack as CSV, for spreadsheets and animation tools that read per-frame curves
// (docs/formats.md, "Per-frame weights (.csv)"): a header row `time,TARGET,...` with the track's
// target names (the model's), then one row per frame, the frame's time f / fps in seconds and its
// weights.

#include <filesystem>

#include "facecap/lipsync/viseme_track.h"

namespace facecap::lipsync {

// The CSV text (RFC 4180: a name holding a comma, a quote or a line break is quoted). Throws what
// validate_weight_track throws (model_weights.h), naming "weights CSV".
std::string format_weights_csv(const WeightTrack& track);

// Writes format_weights_csv(track) to `path` atomically. Throws facecap::Error: as
// format_weights_csv, naming `path`; io when it cannot be written.
void write_weights_csv(const std::filesystem::path& path, const WeightTrack& track);

}  // namespace facecap::lipsync
