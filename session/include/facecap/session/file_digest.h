#pragma once
// Sizes and SHA-256 checksums of a session's files (OpenSSL), as the journal records them.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace facecap::session {

struct FileDigest {
  std::string path;  // relative to the session folder, '/' separators
  std::uint64_t bytes = 0;
  std::string sha256;  // lower-case hex
};

// SHA-256 of bytes in memory, lower-case hex.
std::string sha256_hex(std::string_view bytes);
// SHA-256 and size of root/relative. Throws facecap::Error: file_not_found, io.
FileDigest digest_file(const std::filesystem::path& root, const std::filesystem::path& relative);
// Every regular file under root/relative (a file or a folder), sorted by path; their paths are
// relative to root. Throws facecap::Error: file_not_found, io.
std::vector<FileDigest> digest_tree(const std::filesystem::path& root, const std::filesystem::path& relative);

}  // namespace facecap::session
