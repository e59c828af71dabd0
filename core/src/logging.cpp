#include "facecap/core/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

namespace facecap {

void configure_logging(int verbosity) {
  // Configured again when a command runs other commands in-process (facecap demo): reuse the logger.
  auto logger = spdlog::get("facecap");
  if (!logger) logger = spdlog::stderr_color_mt("facecap");
  logger->set_pattern("%^%l%$: %v");
  spdlog::level::level_enum level = spdlog::level::info;
  if (verbosity < 0) level = spdlog::level::err;
  else if (verbosity == 1) level = spdlog::level::debug;
  else if (verbosity >= 2) level = spdlog::level::trace;
  logger->set_level(level);
  spdlog::set_default_logger(logger);
}

}  // namespace facecap
