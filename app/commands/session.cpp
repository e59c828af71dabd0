// facecap session check DIR: is a session on disk whole? The manifest reads, every committed take
// and the calibration captures are there with the sizes and SHA-256 sums the manifest recorded,
// and every take is one of the plan's. Exit 1 (check_failed) when anything is wrong.
#include <sstream>

#include "steps.h"
#include "facecap/capture/session.h"
#include "facecap/core/error.h"

namespace facecap::app {

CommandResult session_check_step(const std::string& dir) {
  const capture::SessionManifest manifest = capture::read_session(dir);
  const std::vector<std::string> problems = capture::verify_session(dir);
  std::size_t files = manifest.calibration_files.size();
  for (const auto& take : manifest.takes) files += take.files.size();
  nlohmann::json takes = nlohmann::json::array();
  for (const auto& take : manifest.takes) takes.push_back(take.name);
  CommandResult r;
  r.json = {{"session", dir},          {"subject", manifest.subject},
            {"planned", manifest.plan.size()}, {"committed", takes},
            {"files_checked", files},  {"calibration", manifest.calibration.has_value()},
            {"problems", problems},    {"sound", problems.empty()}};
  std::ostringstream human;
  if (!problems.empty()) {
    // The result goes out with the error (the operator needs the list), in one object.
    for (const auto& p : problems) human << "problem: " << p << "\n";
    r.failure = Error(ErrorKind::check_failed, dir,
                      std::to_string(problems.size()) + " problem(s), the first: " + problems.front());
  } else {
    human << dir << ": sound. " << manifest.takes.size() << " of " << manifest.plan.size()
          << " planned takes committed, " << files << " files match their checksums"
          << (manifest.calibration ? ", calibration captures included" : "") << "\n";
  }
  r.human = human.str();
  return r;
}

void add_session_commands(CLI::App& root, Context& ctx) {
  CLI::App* group = root.add_subcommand("session", "inspect capture sessions on disk");
  group->require_subcommand(1);
  CLI::App* check = group->add_subcommand("check", "verify a session: manifest, every committed take, checksums");
  auto dir = std::make_shared<std::string>();
  check->add_option("DIR", *dir, "the session folder (holding session.json)")->required();
  check->callback([&ctx, dir] { ctx.action = [&ctx, dir] { return ctx.finish(session_check_step(*dir)); }; });
}

}  // namespace facecap::app
