#pragma once
// The takes a session captures, in order.

#include <string>
#include <vector>

namespace facecap::capture {

// The canonical takes of a full session (docs/formats.md, "Canonical names"): the neutral, the
// eleven base faces in their fixed order, then the fifteen visemes.
std::vector<std::string> default_take_names();

}  // namespace facecap::capture
