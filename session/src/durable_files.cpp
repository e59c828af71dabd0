#include "facecap/session/durable_files.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

#include "facecap/core/error.h"

namespace facecap::session {
namespace fs = std::filesystem;

void sync_path(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(ErrorKind::io, path.string(), std::string("cannot open to flush: ") + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  if (rc != 0) throw Error(ErrorKind::io, path.string(), std::string("cannot flush to disk: ") + std::strerror(saved));
}

void sync_tree(const fs::path& dir) {
  std::vector<fs::path> folders;
  try {
    for (const auto& entry : fs::recursive_directory_iterator(dir)) {
      if (entry.is_directory()) folders.push_back(entry.path());
      else if (entry.is_regular_file()) sync_path(entry.path());
    }
  } catch (const fs::filesystem_error& e) {
    throw Error(ErrorKind::io, dir.string(), "cannot list to flush: " + e.code().message());
  }
  // Deepest first: a folder's entry in its parent is flushed after the folder's own entries.
  std::sort(folders.begin(), folders.end(), [](const fs::path& a, const fs::path& b) {
    return std::distance(a.begin(), a.end()) > std::distance(b.begin(), b.end());
  });
  for (const auto& f : folders) sync_path(f);
  sync_path(dir);
}

void rename_durably(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  if (fs::exists(to, ec)) throw Error(ErrorKind::io, to.string(), "exists already; an attempt is never overwritten");
  if (::rename(from.c_str(), to.c_str()) != 0)
    throw Error(ErrorKind::io, to.string(), std::string("cannot rename into place: ") + std::strerror(errno));
  sync_path(to.parent_path());
  if (from.parent_path() != to.parent_path()) sync_path(from.parent_path());
}

}  // namespace facecap::session
