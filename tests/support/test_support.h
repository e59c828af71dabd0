#pragma once
// Shared helpers for tests: where things are, scratch folders, running the facecap executable.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "facecap/core/error.h"

// In a test body or a fixture's SetUp: skips the test, saying what is missing, unless
// shared_data() / relative exists (GTEST_SKIP returns from the function it is in, hence a macro).
#define FACECAP_SKIP_WITHOUT_SHARED_DATA(relative)                                                \
  do {                                                                                            \
    if (const std::string facecap_missing = ::facecap::test::missing_shared_data(relative);       \
        !facecap_missing.empty())                                                                 \
      GTEST_SKIP() << facecap_missing;                                                            \
  } while (false)

namespace facecap::test {

// The real captures with reference figures: ../shared/data beside the project (FACECAP_SHARED_DATA
// at configure time). CI and developers have it; a user's clone does not, so a test that reads it
// starts with FACECAP_SKIP_WITHOUT_SHARED_DATA. What the program needs ships in assets/
// (facecap::asset_path, core/assets.h) and is always there.
std::filesystem::path shared_data();
// Empty when shared_data() / relative exists, otherwise why a test that needs it is skipped.
std::string missing_shared_data(const std::string& relative);
// The project's fixtures/ folder.
std::filesystem::path fixtures();
// build/facecap.
std::filesystem::path facecap_executable();

// A fresh empty folder under the build tree, removed when the object goes away.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct ProcessResult {
  int exit_code = -1;  // the exit status, or 128 + signal number if killed by a signal
  std::string out;     // what it wrote on stdout
  std::string err;     // what it wrote on stderr
  std::vector<std::string> err_lines() const;
};

// Runs a program with arguments (no shell), waits at most `timeout_s`, kills it after that
// (exit_code is then 128 + SIGKILL).
ProcessResult run_process(const std::filesystem::path& program, const std::vector<std::string>& args,
                          double timeout_s = 120);
// Runs build/facecap.
ProcessResult run_facecap(const std::vector<std::string>& args, double timeout_s = 120);

void write_text(const std::filesystem::path& path, const std::string& text);

// Whether a killed capture left an uncommitted attempt of `session` (SESSION/.incoming/) whose scan
// frames were only partly written: fewer than `scan_frames` in its scan/frames/.
bool killed_while_writing_frames(const std::filesystem::path& session, int scan_frames);

// The kind of the facecap::Error that `f` throws, or nothing when it throws none, so that a test
// expecting an error checks its kind: EXPECT_EQ(thrown_kind([&] { ... }), ErrorKind::usage).
template <typename F>
std::optional<ErrorKind> thrown_kind(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.kind();
  }
  return std::nullopt;
}

}  // namespace facecap::test
