#pragma once
// A part of a base-face model beside the face mesh: an eyeball or the mouth interior (teeth and a
// dark cavity), so that an open viseme or a blink shows what is behind the wireframe's open lips
// and lids instead of a hole. A part is a textured mesh of its own topology with one placement
// per model target, given as the part's own vertex positions (docs/formats.md, "Model directory"):
// an eyeball moves rigidly with the head (and may turn for gaze), the mouth interior's lower half
// follows the jaw and its cavity the lips; blending mixes a part's positions by the same rule as
// the face's, v = v_n + sum_i R_i (v_i - v_n).

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "facecap/blend/mesh.h"

namespace facecap::blend {

struct Part {
  std::string name;  // letters, digits and '_' (a file name): "eye_left", "eye_right", "mouth"
  Mesh mesh;         // the neutral's placement (rig frame, metres), with uvs and triangles
  cv::Mat texture;   // CV_8UC3 (BGR in memory, RGB in the PNG), any size, addressed by mesh.uvs
  // One per model target, in the model's target order: the part's vertex positions for that
  // target (same count and order as mesh.positions).
  std::vector<Eigen::Matrix3Xf> target_positions;
};

// Empty when `part` is consistent with a model of `target_count` targets; otherwise the first
// problem, naming the part ("part 'mouth' has 26 placements, the model has 27 targets").
std::string validate_part(const Part& part, std::size_t target_count);

}  // namespace facecap::blend
