#pragma once
// Opening the canonical face mesh's mouth and eyes: MediaPipe closes the inner lip margin and the
// lid margins over with fill triangles; the standard wireframe has them open so that lips and lids
// can part.

#include <array>
#include <string>
#include <vector>

#include "facecap/blend/mesh.h"

namespace facecap::fusion::tools {

// A margin of MediaPipe's face mesh, its vertices in order around it (0-based landmark numbers).
struct Opening {
  std::string name;  // the boundary loop it becomes: "mouth", "eye_right", "eye_left"
  std::vector<int> ring;
};

// The inner lip margin and the two lid margins of MediaPipe's face-mesh topology.
const std::array<Opening, 3>& canonical_openings();

// Removes the triangles that fill `opening`: all three corners on the ring and the centroid inside
// the ring's polygon in the UV layout (which has no overlaps), so a lip or lid triangle that only
// touches the ring stays. Returns how many it removed.
int remove_fill(blend::Mesh* mesh, const Opening& opening);

}  // namespace facecap::fusion::tools
