#pragma once
// The canonical target names (docs/formats.md): the neutral, the eleven base faces in their fixed
// order with the operator's prompts and FACS action units, and the viseme sets.

#include <optional>
#include <span>
#include <string_view>

namespace facecap::blend {

enum class TargetKind { neutral, base, viseme };

struct Expression {
  std::string_view name;
  TargetKind kind;
  std::string_view prompt_en;
  std::string_view prompt_ja;
  std::string_view facs;   // FACS action units, "AU9"; empty for visemes
  std::string_view arkit;  // the nearest ARKit blend shape name(s), for exporters
};

inline constexpr std::string_view kNeutral = "neutral";

// The neutral, then the eleven base faces in their fixed order.
std::span<const Expression> base_faces();
// The fifteen OVR / OpenXR visemes (viseme_sil first).
std::span<const Expression> visemes();
// The six visemes of a Japanese plan (viseme_a, viseme_i, viseme_u, viseme_e, viseme_o, viseme_N).
std::span<const Expression> japanese_visemes();

// Any of the above by name.
std::optional<Expression> find_expression(std::string_view name);

}  // namespace facecap::blend
