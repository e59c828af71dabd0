// facecap session check DIR: is a session on disk whole? The manifest reads, every committed take
// and the calibration captures are there with the sizes and SHA-256 sums the manifest recorded,
// and every take is one of the plan's. Exit 1 (check_failed) when anything is wrong.
#include "../cli.h"
#include "facecap/capture/session.h"
#include "facecap/core/error.h"

namespace facecap::app {

void add_session_commands(CLI::App& root, Context& ctx) {
  CLI::App* group = root.add_subcommand("session", "inspect capture sessions on disk");
  group->require_subcommand(1);
  CLI::App* check = group->add_subcommand("check", "verify a session: manifest, every committed take, checksums");
  auto dir = std::make_shared<std::string>();
  check->add_option("DIR", *dir, "the session folder (holding session.json)")->required();
  check->callback([&ctx, dir] {
    ctx.action = [&ctx, dir] {
      const capture::SessionManifest manifest = capture::read_session(*dir);
      const std::vector<std::string> problems = capture::verify_session(*dir);
      std::size_t files = manifest.calibration_files.size();
      for (const auto& take : manifest.takes) files += take.files.size();
      nlohmann::json takes = nlohmann::json::array();
      for (const auto& take : manifest.takes) takes.push_back(take.name);
      const nlohmann::json result = {{"session", *dir},       {"subject", manifest.subject},
                                     {"planned", manifest.plan.size()}, {"committed", takes},
                                     {"files_checked", files}, {"calibration", manifest.calibration.has_value()},
                                     {"problems", problems},   {"sound", problems.empty()}};
      if (!problems.empty()) {
        // The result still goes out (the operator needs the list), then the one-line error.
        ctx.report(result, [&](std::ostream& out) {
          for (const auto& p : problems) out << "problem: " << p << "\n";
        });
        throw Error(ErrorKind::check_failed, *dir,
                    std::to_string(problems.size()) + " problem(s), the first: " + problems.front());
      }
      ctx.report(result, [&](std::ostream& out) {
        out << *dir << ": sound. " << manifest.takes.size() << " of " << manifest.plan.size()
            << " planned takes committed, " << files << " files match their checksums"
            << (manifest.calibration ? ", calibration captures included" : "") << "\n";
      });
      return 0;
    };
  });
}

}  // namespace facecap::app
