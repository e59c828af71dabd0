#pragma once
// The session directory on disk (docs/formats.md "Session directory"): what a capture session
// (real or virtual) leaves behind, and the reader that checks it.
//
//   SESSION/session.json              manifest: format facecap-session, version 1, subject, plan,
//                                     takes with their files and SHA-256 checksums
//   SESSION/takes/NAME/photo.png      the still camera's photo of the take
//   SESSION/takes/NAME/scan/          the raw scan folder of the take (sequence.json, frames/)
//   SESSION/calibration/              optional: calibration captures (facecap-calib-captures)
//
// A take is committed when its entry is in session.json; the manifest is rewritten atomically
// after each take, so an interrupted session holds only whole takes and resumes after the last.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace facecap::capture {

struct FileDigest {
  std::string path;  // relative to the session folder, '/' separators
  std::uint64_t bytes = 0;
  std::string sha256;  // lower-case hex
};

struct TakeRecord {
  std::string name;   // a canonical expression name (blend/expressions.h)
  std::string photo;  // relative path of the photo
  std::string scan;   // relative path of the raw scan folder
  std::vector<FileDigest> files;  // every file of the take
};

struct SessionManifest {
  static constexpr int kVersion = 1;
  std::string subject;
  std::vector<std::string> plan;  // take names in capture order
  std::vector<TakeRecord> takes;  // committed takes, in capture order
  std::optional<std::string> calibration;  // relative path of calibration captures, if recorded
  std::vector<FileDigest> calibration_files;

  const TakeRecord* find(const std::string& name) const;
};

// SHA-256 and size of a file. Throws facecap::Error: file_not_found, io.
FileDigest digest_file(const std::filesystem::path& root, const std::filesystem::path& relative);
// Every regular file under root/relative (a file or a folder), sorted by path.
std::vector<FileDigest> digest_tree(const std::filesystem::path& root, const std::filesystem::path& relative);

// Writes a session folder take by take. Creates the folder; with an existing session.json it
// resumes (the plan must agree). Throws facecap::Error: io, inconsistent (plan mismatch).
class SessionWriter {
 public:
  SessionWriter(const std::filesystem::path& dir, const std::string& subject, const std::vector<std::string>& plan);
  const std::filesystem::path& dir() const { return dir_; }
  // The folder a take's files go to (created): SESSION/takes/NAME.
  std::filesystem::path take_dir(const std::string& name) const;
  // Records a take whose photo.png and scan/ are already written under take_dir(name).
  void commit_take(const std::string& name);
  // Records calibration captures written under SESSION/calibration.
  void commit_calibration();
  const SessionManifest& manifest() const { return manifest_; }

 private:
  void save() const;
  std::filesystem::path dir_;
  SessionManifest manifest_;
};

// Reads session.json. Throws facecap::Error: file_not_found, malformed (naming the key),
// unsupported_version.
SessionManifest read_session(const std::filesystem::path& dir);
std::string format_session(const SessionManifest& manifest);

// Every problem with a session: missing or changed files (size, checksum), takes outside the
// plan. Empty when the session is sound.
std::vector<std::string> verify_session(const std::filesystem::path& dir);

}  // namespace facecap::capture
