#pragma once
// The project's one error type. Every failure a user or a device can cause is thrown as a
// facecap::Error with a kind; the executable maps kinds to the exit codes of
// docs/errors.md. Assertions are kept for the project's own bugs.

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace facecap {

enum class ErrorKind {
  usage,                // a flag or argument is missing, unknown or malformed (exit 2)
  file_not_found,       // an input file or folder does not exist (exit 3)
  malformed,            // an input file cannot be parsed or holds impossible values (exit 3)
  unsupported_version,  // a file's format/version is not one this build reads (exit 3)
  inconsistent,         // inputs disagree: sizes, counts, topologies (exit 3)
  device_not_found,     // no device answers to the URI (exit 4)
  device_busy,          // the device is held by another process (exit 4)
  timeout,              // the device did not deliver in time (exit 4)
  disconnected,         // the device went away or stopped answering (exit 4)
  unsupported_setting,  // the device refuses a setting (exit 4)
  incomplete_frame,     // a frame arrived damaged (exit 4)
  check_failed,         // the command ran but its result fails its own check (exit 1)
  io,                   // the output could not be written (exit 3: the path given is unusable)
  cancelled,            // the caller stopped the job (a CancelToken, core/progress.h) (exit 130)
  internal,             // a bug in facecap (exit 70)
};

// Exit code (docs/errors.md) for an error kind.
int exit_code_for(ErrorKind kind) noexcept;

// Stable lower-case name of a kind ("malformed", "timeout", ...), used in --json output.
std::string_view to_string(ErrorKind kind) noexcept;
// The kind named by to_string(), or empty for a name that is not one.
std::optional<ErrorKind> error_kind_from_string(std::string_view name) noexcept;

class Error : public std::runtime_error {
 public:
  // `subject` names the file, device or flag the problem is about; it leads the message.
  Error(ErrorKind kind, std::string subject, const std::string& problem);
  ErrorKind kind() const noexcept { return kind_; }
  const std::string& subject() const noexcept { return subject_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  ErrorKind kind_;
  std::string subject_;
  std::string problem_;
};

}  // namespace facecap
