#pragma once
// A range finder that replays a recorded raw scan folder (docs/formats.md), so that a recorded scan
// goes through acquisition, decoding and triangulation again and comes out identical.
//
// The replay projector accepts exactly the recorded sequence: showing a pattern other than the
// recorded pattern of that index fails (inconsistent), so a replay can never pair frames with the
// wrong patterns. The replay camera returns, on each trigger, the recorded frame of the pattern the
// projector is showing, with that pattern index.
//
// URIs: replay://DIR where DIR holds sequence.json (the devices layer's replay backend owns other
// recordings under the same scheme; open_scan_range_finder() tells them apart by sequence.json).

#include <filesystem>
#include <memory>
#include <string>

#include "facecap/devices/backend.h"
#include "facecap/structured_light/scan_frames.h"

namespace facecap::structured_light {

// True when `dir` is a raw scan folder (it holds sequence.json).
bool is_scan_folder(const std::filesystem::path& dir);

// What a replay pair plays. Its owner may load another recorded scan between scans (a session's
// replay serves each attempt its own, capture/session_replay.h); the patterns must stay the
// recorded sequence's, which the projector checks pattern by pattern.
struct ScanReplay {
  std::string uri;
  ScanFrames scan;
  int current = -1;  // the pattern lit now, -1: none
};

// The replay pair over a recorded scan folder. Throws what read_scan_frames throws.
devices::RangeFinderDevices open_scan_replay(const std::filesystem::path& dir);
// The replay pair over `replay`, shared with its owner; replay->scan must hold frames.
devices::RangeFinderDevices open_scan_replay(std::shared_ptr<ScanReplay> replay);

// Opens a range finder by URI: replay://DIR of a scan folder here, anything else through the
// registered backends (devices::open_range_finder). Throws facecap::Error as those do.
devices::RangeFinderDevices open_scan_range_finder(const std::string& uri);

}  // namespace facecap::structured_light
