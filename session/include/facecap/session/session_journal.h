#pragma once
// The session's append-only journal (docs/formats.md "Session directory"): SESSION/journal.jsonl,
// one JSON object per line, the truth of what a session holds. Each line carries `seq` (1, 2, ...)
// and `line_sha256`, the SHA-256 of the line's object without that key, so a line torn by a crash
// (the last one, half written) is told from a committed one and ignored; a damaged line anywhere
// else is a problem a check reports.
//
// Threads: one writer per session; readers read the file as it is.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace facecap::session {

struct JournalContents {
  std::vector<nlohmann::json> entries;  // the good lines, `seq` and `line_sha256` removed
  std::vector<std::string> problems;    // damaged or out-of-order lines before the last
  std::uint64_t good_bytes = 0;         // the length of the file up to the end of the last good line
  bool torn_tail = false;               // the last line was cut short or fails its checksum
};

// Reads a journal; an absent file is an empty journal. Throws facecap::Error (io).
JournalContents read_journal(const std::filesystem::path& path);

class SessionJournal {
 public:
  // Opens `path` for appending, first cutting away a torn last line (never a committed one).
  // Throws facecap::Error: inconsistent (a damaged line before the last: the session needs a
  // look, not more lines), io.
  explicit SessionJournal(const std::filesystem::path& path);
  SessionJournal(const SessionJournal&) = delete;
  SessionJournal& operator=(const SessionJournal&) = delete;

  const std::vector<nlohmann::json>& entries() const { return entries_; }

  // Appends one line (an object; `seq` and `line_sha256` are added) and flushes it to disk; once it
  // returns, the entry survives a crash. On failure (a full disk) the file is cut back to what it
  // was. Throws facecap::Error (io).
  void append(nlohmann::json entry);

 private:
  std::filesystem::path path_;
  std::vector<nlohmann::json> entries_;
  std::uint64_t size_ = 0;
};

}  // namespace facecap::session
