#pragma once
// The standard wireframe's regions, assigned from the iBUG 68 landmarks' places on the canonical
// face, seen from the front (x across, y down): docs/formats.md, "Standard wireframe", gives the
// rules and their distances.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "facecap/blend/mesh.h"
#include "facecap/fusion/wireframe.h"

namespace facecap::fusion::tools {

// One region per vertex of `mesh` (positions in the wireframe's frame), the first rule that holds.
std::vector<FaceRegion> assign_regions(const blend::Mesh& mesh, const std::array<int, 68>& ibug68);

// "forehead" (the forehead's vertices well above the brows, between their outer ends) and
// "nose_bridge" (the nose's vertices from the nasion down to iBUG point 29, above the tip and wings).
std::map<std::string, std::vector<int>> rigid_regions(const blend::Mesh& mesh, const std::array<int, 68>& ibug68,
                                                      const std::vector<FaceRegion>& regions);

}  // namespace facecap::fusion::tools
