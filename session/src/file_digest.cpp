#include "facecap/session/file_digest.h"

#include <openssl/evp.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <memory>

#include "facecap/core/error.h"

namespace facecap::session {
namespace fs = std::filesystem;
namespace {

class Sha256 {
 public:
  Sha256() : ctx_(EVP_MD_CTX_new(), EVP_MD_CTX_free) {
    if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
      throw Error(ErrorKind::internal, "sha256", "OpenSSL digest unavailable");
  }
  void add(const char* data, std::size_t n) { EVP_DigestUpdate(ctx_.get(), data, n); }
  std::string hex() {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int len = 0;
    EVP_DigestFinal_ex(ctx_.get(), md, &len);
    std::string out;
    char two[3];
    for (unsigned int i = 0; i < len; ++i) {
      std::snprintf(two, sizeof two, "%02x", md[i]);
      out += two;
    }
    return out;
  }

 private:
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx_;
};

}  // namespace

std::string sha256_hex(std::string_view bytes) {
  Sha256 sha;
  sha.add(bytes.data(), bytes.size());
  return sha.hex();
}

FileDigest digest_file(const fs::path& root, const fs::path& relative) {
  const fs::path path = root / relative;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (!fs::exists(path)) throw Error(ErrorKind::file_not_found, path.string(), "no such file");
    throw Error(ErrorKind::io, path.string(), "cannot be read");
  }
  Sha256 sha;
  std::vector<char> buffer(1 << 16);
  std::uint64_t total = 0;
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = in.gcount();
    if (n > 0) {
      sha.add(buffer.data(), static_cast<std::size_t>(n));
      total += static_cast<std::uint64_t>(n);
    }
  }
  if (in.bad()) throw Error(ErrorKind::io, path.string(), "read failed");
  return {relative.generic_string(), total, sha.hex()};
}

std::vector<FileDigest> digest_tree(const fs::path& root, const fs::path& relative) {
  std::vector<FileDigest> out;
  const fs::path start = root / relative;
  if (fs::is_regular_file(start)) return {digest_file(root, relative)};
  if (!fs::is_directory(start)) throw Error(ErrorKind::file_not_found, start.string(), "no such file or folder");
  try {
    for (const auto& entry : fs::recursive_directory_iterator(start))
      if (entry.is_regular_file()) out.push_back(digest_file(root, fs::relative(entry.path(), root)));
  } catch (const fs::filesystem_error& e) {
    throw Error(ErrorKind::io, start.string(), "cannot list: " + e.code().message());
  }
  std::sort(out.begin(), out.end(), [](const FileDigest& a, const FileDigest& b) { return a.path < b.path; });
  return out;
}

}  // namespace facecap::session
