#include "subdivision_edges.h"

namespace facecap::fusion::internal {
namespace {

// The coarser mesh whose subdivision `fine` is: triangle t of it is the corners of 4t..4t+2
// (a, ab, ca), (ab, b, bc), (ca, bc, c), with 4t+3 the middle (ab, bc, ca). False when `fine` does
// not follow that pattern.
bool coarser(const Eigen::Matrix3Xi& fine, Eigen::Matrix3Xi* parent) {
  if (fine.cols() == 0 || fine.cols() % 4 != 0) return false;
  parent->resize(3, fine.cols() / 4);
  for (Eigen::Index t = 0; t < parent->cols(); ++t) {
    const auto c0 = fine.col(4 * t), c1 = fine.col(4 * t + 1), c2 = fine.col(4 * t + 2), middle = fine.col(4 * t + 3);
    const int ab = c0[1], ca = c0[2], bc = c1[2];
    if (c1[0] != ab || c2[0] != ca || c2[1] != bc || middle[0] != ab || middle[1] != bc || middle[2] != ca) return false;
    parent->col(t) << c0[0], c1[1], c2[2];
  }
  return true;
}

// Child k's edge bits from its parent's: corner 0 (a, ab, ca) runs halves of the parent's edges 0
// (a-b) and 2 (c-a) on its edges 0 and 2; corner 1 (ab, b, bc) of edges 0 and 1 on its 0 and 1;
// corner 2 (ca, bc, c) of edges 1 and 2 on its 1 and 2; the middle lies inside.
std::uint8_t child_bits(int k, std::uint8_t parent) {
  static constexpr std::uint8_t kInherited[4] = {0b101, 0b011, 0b110, 0b000};
  return parent & kInherited[k];
}

}  // namespace

int subdivision_levels(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, int max_levels) {
  Eigen::Matrix3Xi level = triangles, parent;
  int levels = 0;
  while (levels < max_levels && coarser(level, &parent)) {
    level.swap(parent);
    ++levels;
  }
  return levels;
}

std::vector<std::uint8_t> coarse_edge_bits(const Eigen::Ref<const Eigen::Matrix3Xi>& triangles, int levels) {
  std::vector<std::uint8_t> bits(static_cast<std::size_t>(triangles.cols() >> (2 * levels)), 0b111);
  for (int l = 0; l < levels; ++l) {
    std::vector<std::uint8_t> finer(bits.size() * 4);
    for (std::size_t t = 0; t < finer.size(); ++t) finer[t] = child_bits(int(t % 4), bits[t / 4]);
    bits.swap(finer);
  }
  return bits;
}

}  // namespace facecap::fusion::internal
