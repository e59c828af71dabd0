#include "facecap/core/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "facecap/core/error.h"

namespace facecap {
namespace fs = std::filesystem;

std::string read_file(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) throw Error(ErrorKind::file_not_found, path.string(), "no such file");
  if (fs::is_directory(status)) throw Error(ErrorKind::malformed, path.string(), "is a folder, not a file");
  const auto size = fs::file_size(path, ec);
  if (ec) throw Error(ErrorKind::io, path.string(), "cannot read its size: " + ec.message());
  if (size > max_bytes) {
    throw Error(ErrorKind::malformed, path.string(),
                "is " + std::to_string(size) + " bytes, more than the " + std::to_string(max_bytes) + " allowed");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorKind::io, path.string(), std::string("cannot open: ") + std::strerror(errno));
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (in.gcount() != static_cast<std::streamsize>(size)) {
    throw Error(ErrorKind::io, path.string(), "short read (the file changed while it was read)");
  }
  return bytes;
}

void ensure_directory(const fs::path& path) {
  if (path.empty()) return;
  std::error_code ec;
  fs::create_directories(path, ec);
  if (ec) throw Error(ErrorKind::io, path.string(), "cannot create folder: " + ec.message());
  if (!fs::is_directory(path)) throw Error(ErrorKind::io, path.string(), "exists and is not a folder");
}

void write_file_atomic(const fs::path& path, std::string_view bytes) {
  const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
  ensure_directory(parent);
  std::string tmp = (parent / ("." + path.filename().string() + ".tmp-XXXXXX")).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) throw Error(ErrorKind::io, path.string(), std::string("cannot create: ") + std::strerror(errno));
  auto fail = [&](const char* what) {
    const int saved = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::io, path.string(), std::string(what) + ": " + std::strerror(saved));
  };
  std::size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("cannot write");
    }
    written += static_cast<std::size_t>(n);
  }
  if (::fchmod(fd, 0644) != 0) fail("cannot set permissions");
  if (::fsync(fd) != 0) fail("cannot flush to disk");
  if (::close(fd) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::io, path.string(), std::string("cannot close: ") + std::strerror(saved));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(tmp.c_str());
    throw Error(ErrorKind::io, path.string(), std::string("cannot replace: ") + std::strerror(saved));
  }
}

}  // namespace facecap
