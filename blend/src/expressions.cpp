#include "facecap/blend/expressions.h"

#include <array>

namespace facecap::blend {
namespace {

using K = TargetKind;

constexpr std::array<Expression, 12> kBaseFaces{{
    {"neutral", K::neutral, "relax your face and look at the camera", "力を抜いてカメラを見る", "", ""},
    {"nose_wrinkle", K::base, "wrinkle your nose", "鼻に皺を寄せる", "AU9", "noseSneerLeft+noseSneerRight"},
    {"brow_knit", K::base, "knit your brows", "眉を寄せる", "AU4", "browDownLeft+browDownRight"},
    {"eyes_wide", K::base, "open your eyes wide", "目を開ける", "AU5", "eyeWideLeft+eyeWideRight"},
    {"brow_raise", K::base, "raise your eyebrows", "眉を上げる", "AU1+2", "browInnerUp+browOuterUpLeft+browOuterUpRight"},
    {"mouth_open_wide", K::base, "open your mouth wide", "口を大きく開ける", "AU27", "jawOpen"},
    {"eyes_close", K::base, "close your eyes", "目を閉じる", "AU43", "eyeBlinkLeft+eyeBlinkRight"},
    {"cheek_raise", K::base, "raise your cheeks", "頬を上げる", "AU6", "cheekSquintLeft+cheekSquintRight"},
    {"upper_lip_raise", K::base, "raise your upper lip", "上唇を上げる", "AU10", "mouthUpperUpLeft+mouthUpperUpRight"},
    {"lower_lip_depress", K::base, "lower your lower lip", "下唇を下げる", "AU16", "mouthLowerDownLeft+mouthLowerDownRight"},
    {"mouth_corner_depress", K::base, "pull the corners of your mouth down", "口角を下げる", "AU15",
     "mouthFrownLeft+mouthFrownRight"},
    {"mouth_stretch", K::base, "pull your mouth sideways", "口を横に引く", "AU20", "mouthStretchLeft+mouthStretchRight"},
}};

// Prompts say the sound the mouth makes; the ARKit column is left empty (visemes are not ARKit shapes).
constexpr std::array<Expression, 15> kVisemes{{
    {"viseme_sil", K::viseme, "silence: lips closed and relaxed", "無音: 口を軽く閉じる", "", ""},
    {"viseme_PP", K::viseme, "say 'p' as in 'put', lips pressed", "「ぱ」の口で唇を閉じる", "", ""},
    {"viseme_FF", K::viseme, "say 'f' as in 'fat', lip under teeth", "「ふ」(f) の口", "", ""},
    {"viseme_TH", K::viseme, "say 'th' as in 'think'", "舌先を歯の間に (th)", "", ""},
    {"viseme_DD", K::viseme, "say 'd' as in 'dig'", "「だ」の口", "", ""},
    {"viseme_kk", K::viseme, "say 'k' as in 'call'", "「か」の口", "", ""},
    {"viseme_CH", K::viseme, "say 'ch' as in 'chair'", "「ちゃ」の口", "", ""},
    {"viseme_SS", K::viseme, "say 's' as in 'sir'", "「さ」の口", "", ""},
    {"viseme_nn", K::viseme, "say 'n' as in 'lot' or 'not'", "「な」の口", "", ""},
    {"viseme_RR", K::viseme, "say 'r' as in 'red'", "「ら」の口 (r)", "", ""},
    {"viseme_aa", K::viseme, "say 'a' as in 'car'", "「あ」の口", "", ""},
    {"viseme_E", K::viseme, "say 'e' as in 'bed'", "「え」の口", "", ""},
    {"viseme_ih", K::viseme, "say 'i' as in 'tip'", "「い」の口", "", ""},
    {"viseme_oh", K::viseme, "say 'o' as in 'toe'", "「お」の口", "", ""},
    {"viseme_ou", K::viseme, "say 'ou' as in 'book'", "「う」の口", "", ""},
}};

constexpr std::array<Expression, 6> kJapaneseVisemes{{
    {"viseme_a", K::viseme, "say 'a'", "「あ」と言う", "", ""},
    {"viseme_i", K::viseme, "say 'i'", "「い」と言う", "", ""},
    {"viseme_u", K::viseme, "say 'u'", "「う」と言う", "", ""},
    {"viseme_e", K::viseme, "say 'e'", "「え」と言う", "", ""},
    {"viseme_o", K::viseme, "say 'o'", "「お」と言う", "", ""},
    {"viseme_N", K::viseme, "say 'n' (ん)", "「ん」と言う", "", ""},
}};

}  // namespace

std::span<const Expression> base_faces() { return kBaseFaces; }
std::span<const Expression> visemes() { return kVisemes; }
std::span<const Expression> japanese_visemes() { return kJapaneseVisemes; }

std::optional<Expression> find_expression(std::string_view name) {
  for (auto set : {base_faces(), visemes(), japanese_visemes()})
    for (const Expression& e : set)
      if (e.name == name) return e;
  return std::nullopt;
}

}  // namespace facecap::blend
