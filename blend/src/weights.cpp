#include "facecap/blend/weights.h"

#include <charconv>
#include <cmath>

#include "facecap/blend/model.h"
#include "facecap/core/error.h"

namespace facecap::blend {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::vector<std::pair<std::string, double>> parse_weight_list(std::string_view text, const std::string& flag) {
  std::vector<std::pair<std::string, double>> out;
  if (trim(text).empty()) return out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string_view::npos) comma = text.size();
    const std::string_view item = trim(text.substr(start, comma - start));
    start = comma + 1;
    if (item.empty()) throw Error(ErrorKind::usage, flag, "has an empty item (expected NAME=W[,NAME=W...])");
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos) throw Error(ErrorKind::usage, flag, "'" + std::string(item) + "' has no '=' (expected NAME=W)");
    const std::string name(trim(item.substr(0, eq)));
    const std::string_view value_text = trim(item.substr(eq + 1));
    if (name.empty()) throw Error(ErrorKind::usage, flag, "'" + std::string(item) + "' has no target name");
    double value = 0;
    const auto [end, ec] = std::from_chars(value_text.data(), value_text.data() + value_text.size(), value);
    if (value_text.empty() || ec != std::errc() || end != value_text.data() + value_text.size() || !std::isfinite(value)) {
      throw Error(ErrorKind::usage, flag, "weight of '" + name + "' is '" + std::string(value_text) + "', not a number");
    }
    for (const auto& [n, w] : out)
      if (n == name) throw Error(ErrorKind::usage, flag, "'" + name + "' is given twice");
    out.emplace_back(name, value);
    if (comma == text.size()) break;
  }
  return out;
}

std::vector<float> resolve_weights(const std::vector<std::pair<std::string, double>>& list, const Model& model, const std::string& flag) {
  std::vector<float> weights(model.targets.size(), 0.0f);
  for (const auto& [name, value] : list) {
    const int i = model.find(name);
    if (i < 0) {
      std::string known;
      for (const Face& f : model.targets) known += (known.empty() ? "" : ", ") + f.name;
      throw Error(ErrorKind::usage, flag,
                  "'" + name + "' is not a target of the model" + (name == kNeutral ? " (the neutral carries the rest weight)" : "") +
                      " (targets: " + known + ")");
    }
    if (!(value >= 0.0 && value <= 1.0)) {
      throw Error(ErrorKind::usage, flag, "weight of '" + name + "' is " + std::to_string(value) + ", outside [0, 1]");
    }
    weights[static_cast<std::size_t>(i)] = static_cast<float>(value);
  }
  return weights;
}

void check_weights(std::span<const float> weights, std::size_t count) {
  if (weights.size() != count) {
    throw Error(ErrorKind::usage, "weights", std::to_string(weights.size()) + " weights for " + std::to_string(count) + " targets");
  }
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!(weights[i] >= 0.0f && weights[i] <= 1.0f)) {
      throw Error(ErrorKind::usage, "weights", "weight " + std::to_string(i) + " is " + std::to_string(weights[i]) + ", outside [0, 1]");
    }
  }
}

}  // namespace facecap::blend
