// facecap session check|count|edit: a capture session on disk (docs/formats.md "Session
// directory"). `check` verifies the manifest, the journal and every checksum (exit 1 with the list
// of problems); `count` marks the attempt of a take that counts; `edit` adds an operator's
// correction of a take (a landmarks file, say) to the session's edits.
#include <sstream>

#include "steps.h"
#include "facecap/session/session.h"
#include "facecap/session/session_store.h"
#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::app {

namespace {

nlohmann::json counted_json(const session::Session& s) {
  nlohmann::json out = nlohmann::json::object();
  for (const auto& t : s.takes)
    if (const auto* a = t.counted()) out[t.name] = a->number;
  return out;
}

}  // namespace

CommandResult session_check_step(const std::string& dir) {
  const session::SessionCheck check = session::check_session(dir);
  const session::Session& session = check.session;
  const auto& problems = check.problems;
  const std::size_t counted = session.takes.size() - session.remaining().size();
  CommandResult r;
  r.json = {{"session", dir},
            {"subject", session.manifest.subject},
            {"plan", session.plan.name},
            {"planned", session.takes.size()},
            {"counted", counted_json(session)},
            {"remaining", session.remaining()},
            {"journal_entries", check.journal_entries},
            {"files_checked", check.files_checked},
            {"calibration", session.calibration_dir().has_value()},
            {"torn_journal_tail", check.torn_tail},
            {"uncommitted_leftovers", check.leftovers},
            {"problems", problems},
            {"sound", problems.empty()}};
  std::ostringstream human;
  if (!problems.empty()) {
    // The result goes out with the error (the operator needs the list), in one object.
    for (const auto& p : problems) human << "problem: " << p << "\n";
    r.failure = Error(ErrorKind::check_failed, dir,
                      std::to_string(problems.size()) + " problem(s), the first: " + problems.front());
  } else {
    human << dir << ": sound. " << counted << " of " << session.takes.size() << " planned takes counted, "
          << check.journal_entries << " journal entries, " << check.files_checked << " files match their checksums"
          << (session.calibration_dir() ? ", calibration captures included" : "") << "\n";
    if (check.leftovers > 0 || check.torn_tail)
      human << "note: an interrupted attempt or edit left " << check.leftovers << " folder(s)"
            << (check.torn_tail ? " and a torn journal line" : "") << "; resuming the session removes them\n";
  }
  r.human = human.str();
  return r;
}

namespace {

CommandResult count_step(const std::string& dir, const std::string& take, int attempt) {
  session::SessionStore store(dir);
  store.mark_counted(take, attempt);
  CommandResult r;
  r.json = {{"session", dir}, {"take", take}, {"counted", attempt}};
  r.human = dir + ": take " + take + " counts attempt " + std::to_string(attempt) + "\n";
  return r;
}

CommandResult edit_step(const std::string& dir, const std::string& take, const std::string& file) {
  const std::string bytes = read_file(file, 64u << 20);
  session::SessionStore store(dir);
  const std::string name = std::filesystem::path(file).filename().string();
  const auto stored = store.add_edit(take, name, bytes, "file:" + file);
  CommandResult r;
  r.json = {{"session", dir}, {"take", take}, {"edit", stored.string()}};
  r.human = dir + ": take " + take + " edit -> " + stored.string() + "\n";
  return r;
}

}  // namespace

void add_session_commands(CLI::App& root, Context& ctx) {
  CLI::App* group = root.add_subcommand("session", "inspect capture sessions on disk, mark counted attempts, add edits");
  group->require_subcommand(1);

  CLI::App* check = group->add_subcommand("check", "verify a session: manifest, journal, every committed attempt, checksums");
  auto dir = std::make_shared<std::string>();
  check->add_option("DIR", *dir, "the session folder (holding session.json)")->required();
  check->callback([&ctx, dir] { ctx.action = [&ctx, dir] { return ctx.finish(session_check_step(*dir)); }; });

  struct CountArgs {
    std::string dir, take;
    int attempt = 0;
  };
  auto c = std::make_shared<CountArgs>();
  CLI::App* count = group->add_subcommand("count", "mark which committed attempt of a take counts (readers take that one)");
  count->add_option("DIR", c->dir, "the session folder")->required();
  count->add_option("TAKE", c->take, "the take's name (one of the session's plan)")->required();
  count->add_option("ATTEMPT", c->attempt, "the attempt's number (1, 2, ...)")->required();
  count->callback([&ctx, c] { ctx.action = [&ctx, c] { return ctx.finish(count_step(c->dir, c->take, c->attempt)); }; });

  struct EditArgs {
    std::string dir, take, file;
  };
  auto e = std::make_shared<EditArgs>();
  CLI::App* edit = group->add_subcommand(
      "edit", "add an operator's correction of a take (e.g. a landmarks file) to the session's edits, journalled");
  edit->add_option("DIR", e->dir, "the session folder")->required();
  edit->add_option("TAKE", e->take, "the take's name (one of the session's plan)")->required();
  edit->add_option("FILE", e->file, "the file to add; it keeps its file name under edits/TAKE/edit-N/")->required();
  edit->callback([&ctx, e] { ctx.action = [&ctx, e] { return ctx.finish(edit_step(e->dir, e->take, e->file)); }; });
}

}  // namespace facecap::app
