#pragma once
// The plans of fixtures/plans/, compiled into the library (builtin_plans.cpp.in): the one copy of
// each is the file in fixtures/plans/, and the program needs nothing beside it at run time.

#include <string>
#include <vector>

namespace facecap::session::detail {

struct BuiltinPlan {
  std::string name;  // the file's name without .yaml
  std::string text;  // the file's bytes
};

const std::vector<BuiltinPlan>& builtin_plans();

}  // namespace facecap::session::detail
