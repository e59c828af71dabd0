#include "facecap/core/error.h"

namespace facecap {
namespace {

std::string compose(const std::string& subject, const std::string& problem) {
  std::string message = subject.empty() ? problem : subject + ": " + problem;
  // One line on stderr is the contract: fold any line breaks a library put in its text.
  for (char& c : message) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return message;
}

}  // namespace

Error::Error(ErrorKind kind, std::string subject, const std::string& problem)
    : std::runtime_error(compose(subject, problem)),
      kind_(kind),
      subject_(std::move(subject)),
      problem_(problem) {}

int exit_code_for(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::check_failed:
      return 1;
    case ErrorKind::usage:
      return 2;
    case ErrorKind::file_not_found:
    case ErrorKind::malformed:
    case ErrorKind::unsupported_version:
    case ErrorKind::inconsistent:
    case ErrorKind::io:
      return 3;
    case ErrorKind::device_not_found:
    case ErrorKind::device_busy:
    case ErrorKind::timeout:
    case ErrorKind::disconnected:
    case ErrorKind::unsupported_setting:
    case ErrorKind::incomplete_frame:
      return 4;
    case ErrorKind::cancelled:
      return 130;  // what a shell reports for a job stopped by Ctrl-C (128 + SIGINT)
    case ErrorKind::internal:
      return 70;
  }
  return 70;
}

std::string_view to_string(ErrorKind kind) noexcept {
  switch (kind) {
    case ErrorKind::usage: return "usage";
    case ErrorKind::file_not_found: return "file_not_found";
    case ErrorKind::malformed: return "malformed";
    case ErrorKind::unsupported_version: return "unsupported_version";
    case ErrorKind::inconsistent: return "inconsistent";
    case ErrorKind::device_not_found: return "device_not_found";
    case ErrorKind::device_busy: return "device_busy";
    case ErrorKind::timeout: return "timeout";
    case ErrorKind::disconnected: return "disconnected";
    case ErrorKind::unsupported_setting: return "unsupported_setting";
    case ErrorKind::incomplete_frame: return "incomplete_frame";
    case ErrorKind::check_failed: return "check_failed";
    case ErrorKind::io: return "io";
    case ErrorKind::cancelled: return "cancelled";
    case ErrorKind::internal: return "internal";
  }
  return "internal";
}

std::optional<ErrorKind> error_kind_from_string(std::string_view name) noexcept {
  for (int k = 0; k <= static_cast<int>(ErrorKind::internal); ++k) {
    if (to_string(static_cast<ErrorKind>(k)) == name) return static_cast<ErrorKind>(k);
  }
  return std::nullopt;
}

}  // namespace facecap
