#pragma once
// Making a folder of files survive a crash or a power cut: each file and folder flushed to disk
// (fsync), then one rename into place and a flush of the folder that now names it. What a crash
// leaves is either the old state or the whole new folder, never a folder with missing parts.

#include <filesystem>

namespace facecap::session {

// fsync of one file or folder. Throws facecap::Error (io) naming it.
void sync_path(const std::filesystem::path& path);
// fsync of every file under `dir`, then of every folder, deepest first, `dir` last.
void sync_tree(const std::filesystem::path& dir);
// Renames `from` to `to` (which must not exist) and flushes the folders of both. Throws
// facecap::Error (io).
void rename_durably(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace facecap::session
