#pragma once
// A depth map aligned to the photo: the scan's surface (scan_mesh.h), moved to the photo's instant,
// drawn into the photo camera by the project's one rasteriser (blend/render/gbuffer.h, vertices
// projected with the photo camera's full lens model), so that every photo pixel gets the z of the
// skin it shows.
//
// Holes (pixels without depth, enclosed by pixels with depth: the projector's shadow beside the
// nose, a decoding gap, a triangle dropped at a break) are filled only where the surface around them
// is smooth: a hole no larger than max_hole_area of the image, not touching the image border, whose
// ring of surrounding pixels (ring_px wide) is fitted by a quadric z(x, y) with an RMS residual
// of at most max_fill_rms_m; the hole gets the quadric. Every other hole (around an eye, across the
// face's outline) stays NaN.

#include <opencv2/core.hpp>
#include <string>

#include "facecap/core/rig.h"
#include "facecap/core/rigid3.h"
#include "facecap/structured_light/triangulate.h"

namespace facecap::fusion {

struct AlignedDepthOptions {
  double max_slope = 5.0;          // scan_mesh.h: a break between grid neighbours
  // 1e-3 of the image: ~1 cm^2 of skin at the rig's working distance, whatever the resolution.
  double max_hole_area = 1e-3;
  int ring_px = 2;
  // Residual of the ring's quadric: 0.5 mm lets the scan's own noise through (0.1 mm at 1280x1024,
  // up to ~0.4 mm at 320x256) but not a fold, a lid or the side of the nose.
  double max_fill_rms_m = 0.0005;
  bool IsValid(std::string* error) const;
};

struct AlignedDepth {
  cv::Mat depth;   // CV_32F of the photo's size: z in the photo camera's frame, metres; NaN where none
  cv::Mat filled;  // CV_8U, 255 where depth came from a filled hole
  long covered = 0;        // pixels with depth (filled ones included)
  long filled_pixels = 0;
  int holes_filled = 0, holes_left = 0;  // enclosed holes filled, and left NaN
  std::string FullReport() const;
};

// `photo_from_scan`: the head motion between the scan and the photo (photo_scan_motion.h); identity
// to draw the scan where the rig extrinsics alone put it. Throws facecap::Error: usage (options),
// inconsistent (the rig lacks photo or range_camera).
AlignedDepth depth_in_photo(const structured_light::RangeScan& scan, const Rigid3d& photo_from_scan, const Rig& rig,
                            const AlignedDepthOptions& options = {});

}  // namespace facecap::fusion
