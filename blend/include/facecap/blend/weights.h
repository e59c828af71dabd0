#pragma once
// Blend weights: one R_i in [0, 1] per target of a model. Values outside [0, 1] are refused, never
// clamped, so that a typo cannot quietly become a different expression.

#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace facecap::blend {

struct Model;

// Parses "NAME=W[,NAME=W...]" (blanks around items allowed). Throws facecap::Error (usage, subject
// `flag`) for an empty item, a missing '=', a value that is not a finite number, a name given twice.
std::vector<std::pair<std::string, double>> parse_weight_list(std::string_view text, const std::string& flag = "--weights");

// One weight per model target (in model.targets order), zero where not named. Throws
// facecap::Error (usage, subject `flag`) for a name that is not a target of the model (listing the
// targets) and for a weight outside [0, 1].
std::vector<float> resolve_weights(const std::vector<std::pair<std::string, double>>& list, const Model& model,
                                   const std::string& flag = "--weights");

// Throws facecap::Error (usage) unless every weight is a finite number in [0, 1] and there are
// exactly `count` of them. The blending functions call this on entry.
void check_weights(std::span<const float> weights, std::size_t count);

}  // namespace facecap::blend
