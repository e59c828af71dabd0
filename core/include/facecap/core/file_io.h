#pragma once
// Reading inputs with a size limit and writing outputs atomically. Every file facecap writes goes
// through write_file_atomic: the bytes land in a temporary file beside the target, are flushed to
// disk, and replace the target in one rename, so a crash or a full disk never leaves a half file
// and never damages what was there before.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace facecap {

// Default ceiling for files read whole: far above any rig, board or manifest, far below memory.
inline constexpr std::uintmax_t kMaxReadBytes = std::uintmax_t{1} << 30;

// The whole file. Throws facecap::Error: file_not_found (missing), malformed (a folder, too big),
// io (unreadable).
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxReadBytes);

// Replaces `path` with `bytes` atomically, creating parent folders. Throws facecap::Error (io).
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Creates a folder (and parents) or throws facecap::Error (io) naming it.
void ensure_directory(const std::filesystem::path& path);

}  // namespace facecap
