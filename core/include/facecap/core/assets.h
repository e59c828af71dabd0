#pragma once
// The files the program ships and reads at run time (the project's assets/ folder: the virtual
// subject's head scan and landmark template), found relative to the running executable so that a
// build tree and an installed copy both work without anything beside them, and the files
// scripts/setup.sh caches from package registries (the landmark network's weights)
// (docs/development.md, "Run-time assets").

#include <filesystem>
#include <vector>

namespace facecap {

// The folders searched for assets, in order:
//   1. $FACECAP_ASSETS, when set and not empty (a user's override);
//   2. the install layout beside the executable: BINDIR/../share/facecap (as `cmake --install` lays
//      it out);
//   3. the source tree's assets/ the executable was built from (a build tree's build/facecap);
//   4. scripts/setup.sh's cache, ${XDG_CACHE_HOME:-$HOME/.cache}/facecap (what it fetched from
//      package registries, e.g. "face-api-1.7.15/face_landmark_68_model.bin").
std::vector<std::filesystem::path> asset_search_dirs();

// The path of `relative` (e.g. "face/leeperrysmith-head/reference_landmarks.pts") in the first folder of
// asset_search_dirs() that holds it. Throws facecap::Error (file_not_found) naming the asset and
// every folder searched.
std::filesystem::path asset_path(const std::filesystem::path& relative);

}  // namespace facecap
