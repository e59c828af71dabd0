#pragma once
// Other programs run by the batch layer: Slurm's commands and facecap's own stages. No shell is
// involved; arguments go to the program as they are.

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "facecap/core/error.h"

namespace facecap::batch {

struct CommandOutput {
  int exit_code = -1;  // the exit status, or 128 + the signal that ended it
  std::string out;
  std::string err;
};

// The program's path when `name` is found on PATH (or is a path to an executable), else nothing.
std::optional<std::filesystem::path> find_program(const std::string& name);

// Runs argv[0] (looked up on PATH) with the rest as arguments, stdin from /dev/null, and waits.
// Throws facecap::Error (device_not_found) naming the program when it cannot be started.
CommandOutput run_command(const std::vector<std::string>& argv);

// A started child whose stdout and stderr go to `log` (appended); see wait_nohang.
pid_t spawn_logged(const std::vector<std::string>& argv, const std::filesystem::path& log);

// The exit code of `pid` once it has ended (128 + signal when killed), nothing while it runs.
std::optional<int> wait_nohang(pid_t pid);

// The last `facecap: error: ` line of a facecap's stderr or log, without the prefix (or the text's
// first line when it has none): the one line that names what went wrong.
std::string facecap_error_line(const std::string& text);

// The error kind a facecap exit code stands for (docs/errors.md), for passing a child's error on.
ErrorKind error_kind_for_exit(int exit_code);

}  // namespace facecap::batch
