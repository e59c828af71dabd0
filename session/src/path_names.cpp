#include "facecap/session/path_names.h"

#include "facecap/core/error.h"

namespace facecap::session {

void require_path_safe_name(const std::string& name, const std::string& what) {
  auto refuse = [&](const std::string& why) { throw Error(ErrorKind::usage, what, why); };
  if (name.empty() || name.size() > 128) refuse("must be 1 to 128 characters long");
  for (const char c : name) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) refuse("must not hold control characters (a newline, a tab, ...)");
    if (c == '/' || c == '\\') refuse("'" + name + "' must not hold '/' or '\\': it names one folder or file");
  }
  if (name.front() == '.') refuse("'" + name + "' must not start with '.' (no '..', no hidden files)");
  if (name.front() == ' ' || name.back() == ' ') refuse("'" + name + "' must not start or end with a space");
}

}  // namespace facecap::session
