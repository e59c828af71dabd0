#include "facecap/capture/plan.h"

#include "facecap/blend/expressions.h"

namespace facecap::capture {

std::vector<std::string> default_take_names() {
  std::vector<std::string> out;
  for (const auto& e : blend::base_faces()) out.emplace_back(e.name);
  for (const auto& e : blend::visemes()) out.emplace_back(e.name);
  return out;
}

}  // namespace facecap::capture
