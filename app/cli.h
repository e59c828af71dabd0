#pragma once
// The executable's frame: what every subcommand shares (output mode, verbosity) and the helpers
// that keep stdout for results and stderr for everything human (docs/cli.md).

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

namespace facecap::app {

struct Context {
  bool json = false;  // --json: stdout carries exactly one JSON object
  int verbosity = 0;  // -v / -q
  // Set by the chosen subcommand's parse callback; run by main() once parsing has succeeded, so
  // that errors from the work are mapped to exit codes in one place.
  std::function<int()> action;

  // Prints a command's result: the JSON object with --json, else what `human` writes to stdout.
  void report(const nlohmann::json& result, const std::function<void(std::ostream&)>& human) const;
};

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

// Runs facecap with the given arguments; returns the process exit code. Never throws.
int run(int argc, char** argv);

}  // namespace facecap::app
