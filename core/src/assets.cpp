#include "facecap/core/assets.h"

#include <cstdlib>
#include <string>
#include <system_error>

#include "facecap/core/error.h"

// Both are set by core/CMakeLists.txt; the fallbacks keep the file compilable on its own.
#ifndef FACECAP_ASSETS_FROM_BINDIR
#define FACECAP_ASSETS_FROM_BINDIR "../share/facecap"
#endif
#ifndef FACECAP_SOURCE_ASSETS
#define FACECAP_SOURCE_ASSETS ""
#endif

namespace facecap {
namespace fs = std::filesystem;

namespace {

// The folder holding the running executable; empty when the system cannot say (then only the
// other folders are searched).
fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// Where scripts/setup.sh caches what it fetches from package registries (the landmark network's
// weights): ${XDG_CACHE_HOME:-$HOME/.cache}/facecap; empty when neither variable is set.
fs::path setup_cache_dir() {
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg && *xdg) return fs::path(xdg) / "facecap";
  if (const char* home = std::getenv("HOME"); home && *home) return fs::path(home) / ".cache" / "facecap";
  return {};
}

}  // namespace

std::vector<fs::path> asset_search_dirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("FACECAP_ASSETS"); env && *env) dirs.emplace_back(env);
  if (const fs::path bin = executable_dir(); !bin.empty())
    dirs.push_back((bin / FACECAP_ASSETS_FROM_BINDIR).lexically_normal());
  if (const fs::path source = FACECAP_SOURCE_ASSETS; !source.empty()) dirs.push_back(source);
  if (const fs::path cache = setup_cache_dir(); !cache.empty()) dirs.push_back(cache);
  return dirs;
}

fs::path asset_path(const fs::path& relative) {
  const std::vector<fs::path> dirs = asset_search_dirs();
  std::string searched;
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (fs::exists(dir / relative, ec)) return dir / relative;
    searched += (searched.empty() ? "" : ", ") + dir.string();
  }
  throw Error(ErrorKind::file_not_found, relative.string(),
              "no such asset in " + (searched.empty() ? std::string("any folder") : searched) +
                  " (run scripts/setup.sh, or set FACECAP_ASSETS to the folder holding it)");
}

}  // namespace facecap
