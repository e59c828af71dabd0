#pragma once
// Names that become parts of paths in a session folder (subject ids, operator names, take names,
// edit file names): one folder or file name each, never a way out of the session or a way to
// confuse a terminal or a log.

#include <string>

namespace facecap::session {

// Throws facecap::Error (usage, exit 2) naming `what` (the flag or field) unless `name` is 1..128
// bytes with no '/', '\\', control characters (a newline included), no leading '.' (neither ".."
// nor a hidden file) and no leading or trailing space. Other UTF-8 text (a Japanese name) is fine.
void require_path_safe_name(const std::string& name, const std::string& what);

}  // namespace facecap::session
