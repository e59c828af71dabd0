#include "facecap/session/session_journal.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "facecap/session/durable_files.h"
#include "facecap/session/file_digest.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::session {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kChecksumKey = "line_sha256";
// Far above any session's journal (a line per attempt, edit and mark), far below memory.
constexpr std::uintmax_t kMaxJournalBytes = std::uintmax_t{256} << 20;

// The entry of a line when its checksum holds, else null.
json checked_entry(const std::string& line) {
  json j = json::parse(line, nullptr, false);
  if (!j.is_object() || !j.contains(kChecksumKey) || !j[kChecksumKey].is_string()) return nullptr;
  const std::string sum = j[kChecksumKey].get<std::string>();
  j.erase(kChecksumKey);
  if (sha256_hex(j.dump()) != sum) return nullptr;
  return j;
}

}  // namespace

JournalContents read_journal(const fs::path& path) {
  JournalContents out;
  std::error_code ec;
  if (!fs::exists(path, ec)) return out;
  const std::string text = read_file(path, kMaxJournalBytes);
  std::size_t start = 0;
  int line_number = 0;
  while (start < text.size()) {
    ++line_number;
    const std::size_t end = text.find('\n', start);
    const bool last = end == std::string::npos || end + 1 == text.size();
    json entry = end == std::string::npos ? json(nullptr) : checked_entry(text.substr(start, end - start));
    const std::string where = path.filename().string() + ":" + std::to_string(line_number);
    if (entry.is_null()) {
      if (last) {
        out.torn_tail = true;  // a crash in the middle of an append: its attempt was never committed
        break;
      }
      out.problems.push_back(where + ": damaged line (its checksum does not match)");
    } else {
      const auto expected = static_cast<std::int64_t>(out.entries.size()) + 1;
      if (!entry.contains("seq") || entry["seq"] != expected)
        out.problems.push_back(where + ": out of order (seq must be " + std::to_string(expected) + ")");
      entry.erase("seq");
      out.entries.push_back(std::move(entry));
      out.good_bytes = end + 1;
    }
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

SessionJournal::SessionJournal(const fs::path& path) : path_(path) {
  JournalContents contents = read_journal(path);
  if (!contents.problems.empty())
    throw Error(ErrorKind::inconsistent, path.string(),
                contents.problems.front() + "; run `facecap session check` and repair the session before adding to it");
  entries_ = std::move(contents.entries);
  size_ = contents.good_bytes;
  std::error_code ec;
  if (contents.torn_tail) {
    fs::resize_file(path, size_, ec);
    if (ec) throw Error(ErrorKind::io, path.string(), "cannot cut away a torn last line: " + ec.message());
    sync_path(path);
  }
}

void SessionJournal::append(json entry) {
  entry["seq"] = entries_.size() + 1;
  json line = entry;
  line[kChecksumKey] = sha256_hex(entry.dump());
  const std::string bytes = line.dump() + "\n";
  const bool created = !fs::exists(path_);
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(ErrorKind::io, path_.string(), std::string("cannot open: ") + std::strerror(errno));
  std::size_t written = 0;
  int failure = 0;
  while (written < bytes.size() && !failure) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno != EINTR) failure = errno;
    if (n > 0) written += static_cast<std::size_t>(n);
  }
  if (!failure && ::fdatasync(fd) != 0) failure = errno;
  if (failure) {
    // A full disk or a file-size limit: take the partial line back, so that the next append (once
    // there is room) does not follow a torn one.
    if (::ftruncate(fd, static_cast<off_t>(size_)) == 0) ::fdatasync(fd);
    ::close(fd);
    throw Error(ErrorKind::io, path_.string(), std::string("cannot append: ") + std::strerror(failure));
  }
  ::close(fd);
  if (created) sync_path(path_.parent_path());
  size_ += bytes.size();
  entry.erase("seq");
  entries_.push_back(std::move(entry));
}

}  // namespace facecap::session
