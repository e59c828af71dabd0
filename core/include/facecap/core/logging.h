#pragma once
// Logging goes through spdlog to stderr, never stdout (stdout is for results, docs/cli.md).

namespace facecap {

// verbosity: -1 quiet (errors only), 0 normal (info), 1 verbose (debug), 2 and more (trace).
void configure_logging(int verbosity);

}  // namespace facecap
