#pragma once
// Pictures to check a derived wireframe by eye: its UV layout (regions in colour, the triangles'
// edges, the boundary loops in white, the iBUG points in red) and the mesh shaded from the front
// and turned, wearing that layout as its texture.

#include <filesystem>

#include "facecap/fusion/wireframe.h"

namespace facecap::fusion::tools {

// Writes DIR/uv_layout.png (1024x1024), DIR/front.png and DIR/turned.png (800x800).
// Throws facecap::Error (io).
void write_wireframe_previews(const StandardWireframe& wireframe, const std::filesystem::path& dir);

}  // namespace facecap::fusion::tools
