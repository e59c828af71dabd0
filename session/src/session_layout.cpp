#include "facecap/session/session_layout.h"

#include <set>

#include "facecap/session/session.h"
#include "facecap/core/error.h"

namespace facecap::session {
namespace fs = std::filesystem;

std::string attempt_folder(const std::string& take, int number) {
  return "takes/" + take + "/attempt-" + std::to_string(number);
}

std::string edit_folder(const std::string& take, int number) {
  return "edits/" + take + "/edit-" + std::to_string(number);
}

bool is_calibration_name(const std::string& name) { return name == "calibration" || name == "calibration_end"; }

std::string session_relative_path(const std::string& path, const std::string& where) {
  const fs::path p(path);
  bool inside = !path.empty() && p.is_relative() && path.find('\\') == std::string::npos;
  for (const auto& part : p)
    if (part == ".." || part == ".") inside = false;
  if (!inside) throw Error(ErrorKind::malformed, where, "file path '" + path + "' leaves the session folder");
  return path;
}

namespace {

// The folders root/NAME/PREFIXN for every NAME, e.g. every takes/NAME/attempt-N; nothing else
// there is the writer's, so nothing else is ever taken for a leftover.
std::vector<fs::path> folders_two_down(const fs::path& root, const std::string& prefix) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& named : fs::directory_iterator(root, ec)) {
    if (!named.is_directory(ec)) continue;
    for (const auto& inner : fs::directory_iterator(named.path(), ec))
      if (inner.is_directory(ec) && inner.path().filename().string().starts_with(prefix)) out.push_back(inner.path());
  }
  return out;
}

}  // namespace

std::vector<fs::path> uncommitted_leftovers(const Session& s) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(s.dir / kIncomingFolder, ec)) out.push_back(e.path());
  std::set<fs::path> committed;
  for (const auto& t : s.takes)
    for (const auto& a : t.attempts)
      if (a.status == AttemptStatus::committed) committed.insert(s.dir / a.folder);
  for (const auto& e : s.edits) committed.insert((s.dir / e.digest.path).parent_path());
  for (const auto& [root, prefix] : {std::pair{s.dir / "takes", "attempt-"}, std::pair{s.dir / "edits", "edit-"}})
    for (const auto& f : folders_two_down(root, prefix))
      if (!committed.count(f)) out.push_back(f);
  return out;
}

}  // namespace facecap::session
