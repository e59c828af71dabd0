#pragma once
// Preview rendering: draws a textured triangle mesh as a camera sees it, self-contained
// (mesh + texture + camera -> image).
//
// Vertices are projected with the full CameraModel (lens distortion included); the triangles are
// then drawn by the project's one G-buffer pass (gbuffer.h: straight edges, nearest z wins,
// perspective-correct barycentric coordinates), and a shading pass samples the texture bilinearly
// and, optionally, lights it with ambient light plus a headlight at the camera so that shape
// shows in a preview. Nothing is shared between calls, unless the caller hands in RenderBuffers
// to be reused from one frame to the next.

#include <span>
#include <string>

#include <opencv2/core.hpp>

#include "facecap/blend/mesh.h"
#include "facecap/blend/render/gbuffer.h"
#include "facecap/core/camera_model.h"
#include "facecap/core/rigid3.h"

namespace facecap::blend::render {

struct RenderOptions {
  cv::Scalar background{48, 48, 48};  // BGR
  bool shading = true;                 // false: the texture's colour unlit (albedo view)
  float ambient = 0.35f;               // shading: light from everywhere
  float diffuse = 0.75f;               // shading: headlight, times |cos| of the normal to the view ray
  int supersample = 2;                 // render k times larger and shrink (anti-aliasing), 1..4
  bool IsValid(std::string* error) const;
};

struct RenderSummary {
  int triangles_drawn = 0;   // triangles seen in at least one pixel (at the supersampled size)
  long pixels_covered = 0;   // output pixels the mesh covers (at the supersampled size)
  double seconds = 0;
  std::string report() const;
};

// Renders `mesh` (positions and normals in frame m) with `texture` (CV_8UC3, addressed by the
// mesh's uvs) through `camera` placed at `camera_from_mesh`. Returns a CV_8UC3 image of the
// camera's size. Throws facecap::Error (usage) for invalid options, (inconsistent) for a mesh
// that fails Mesh::validate or an empty texture.
cv::Mat render_mesh(const Mesh& mesh, const cv::Mat& texture, const CameraModel& camera, const Rigid3d& camera_from_mesh,
                    const RenderOptions& options = {}, RenderSummary* summary = nullptr);

// One mesh of a scene and the texture its uvs address. Does not own either.
struct TexturedMesh {
  const Mesh* mesh = nullptr;
  const cv::Mat* texture = nullptr;
};

// The buffers of one render at the supersampled size, which a caller drawing many frames of one
// size (a video) keeps between calls so that they are not allocated and faulted in every frame.
// One per thread: two renders at once must not share them.
struct RenderBuffers {
  GBuffer gbuffer;
  cv::Mat shaded;  // CV_8UC3, before the supersampled image is shrunk
};

// Renders several meshes together, depth-tested against each other in one G-buffer (a face and
// its parts: the eyeballs behind the lids, the mouth interior behind the lips), each shaded with
// its own texture. Same frame, camera, options and errors as render_mesh; the summary counts the
// triangles of all meshes. `buffers`, when given, are reused (and left holding this render's).
cv::Mat render_meshes(std::span<const TexturedMesh> meshes, const CameraModel& camera, const Rigid3d& camera_from_mesh,
                      const RenderOptions& options = {}, RenderSummary* summary = nullptr, RenderBuffers* buffers = nullptr);

// A distortion-free camera of `width` x `height` looking along +z (the rig frame's forward) at
// the mesh's centre from far enough to see all of it, filling about 90% of the shorter side.
// `camera_from_mesh` receives its pose.
CameraModel framing_camera(const Mesh& mesh, int width, int height, Rigid3d* camera_from_mesh);

// camera_from_mesh turned about the vertical axis (rig y) through the mesh's centre by `yaw_rad`:
// the pose of one turntable view.
Rigid3d turntable_pose(const Mesh& mesh, const Rigid3d& camera_from_mesh, double yaw_rad);

}  // namespace facecap::blend::render
