#pragma once
// The executable's frame: what every subcommand shares (output mode, verbosity) and the helpers
// that keep stdout for results and stderr for everything human (docs/cli.md).

#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <nlohmann/json.hpp>
#include <string>

#include "facecap/core/error.h"

namespace facecap::app {

// What a command found: its result, its human text, and the error when the result fails its own
// check (then it is reported with the result, in one object, and sets the exit code).
struct CommandResult {
  nlohmann::json json;  // the --json result, without "ok"
  std::string human;    // what the command prints on stdout without --json
  std::optional<Error> failure;
};

struct Context {
  bool json = false;  // --json: stdout carries exactly one JSON object
  int verbosity = 0;  // -v / -q
  // Set by the chosen subcommand's parse callback; run by main() once parsing has succeeded, so
  // that errors from the work are mapped to exit codes in one place.
  std::function<int()> action;

  // Prints a command's result: the JSON object with --json, else what `human` writes to stdout.
  void report(const nlohmann::json& result, const std::function<void(std::ostream&)>& human) const;
  // Prints a result that fails (a check over tolerance, a solve that did not converge): with --json
  // the one object is the result with "ok": false and the error beside it, else what `human`
  // writes to stdout; then the error's one line on stderr. Returns the error's exit code.
  int report_failure(const nlohmann::json& result, const std::function<void(std::ostream&)>& human,
                     const Error& error) const;
  // Reports `result` (report, or report_failure when it carries a failure); returns the exit code.
  int finish(const CommandResult& result) const;
};

// Ceres talks through glog on stderr (rank-deficiency warnings and the like); facecap reports those
// findings itself, and stderr is for facecap's own lines (docs/cli.md). Commands that solve call it.
void quiet_solver_logs();

// Each file under app/commands/ adds one subcommand (or a group) to the root.
void add_rig_commands(CLI::App& root, Context& ctx);
void add_demo_command(CLI::App& root, Context& ctx);
void add_session_commands(CLI::App& root, Context& ctx);
void add_devices_command(CLI::App& root, Context& ctx);
void add_snap_command(CLI::App& root, Context& ctx);
void add_blend_command(CLI::App& root, Context& ctx);
void add_decode_command(CLI::App& root, Context& ctx);
void add_scan_command(CLI::App& root, Context& ctx);
void add_board_commands(CLI::App& root, Context& ctx);
void add_calib_commands(CLI::App& root, Context& ctx);
void add_sim_commands(CLI::App& root, Context& ctx);
void add_landmarks_command(CLI::App& root, Context& ctx);
void add_build_command(CLI::App& root, Context& ctx);
void add_capture_command(CLI::App& root, Context& ctx);
void add_console_command(CLI::App& root, Context& ctx);
void add_speak_command(CLI::App& root, Context& ctx);
void add_batch_commands(CLI::App& root, Context& ctx);

// Runs facecap with the given arguments; returns the process exit code. Never throws.
int run(int argc, char** argv);

}  // namespace facecap::app
