#pragma once
// The `sim` backend: sim://rig through the same device interfaces hardware backends implement.
//
//   sim://rig as a camera        the still camera (bgr8 or mono8)
//   sim://rig as a range finder  the range camera (mono8 or mono16) and the projector, sharing one
//                                scene: every frame shows the pattern the projector is lit with
//   sim://rig as a projector     the projector alone
//
// Query options: seed=N, size=WxH (both cameras), target=face|plane|board, expression=NAME
// (a canonical name, default neutral), noise=0|1, disconnect_after=N (the range camera goes away
// after N frames: a fault to test the capture's handling of a lost camera). Frames render on demand in next_frame(), on the
// caller's thread (the rendering itself uses OpenCV's pool). Clock domain "sim": frame n is
// stamped n / 30 s.

#include <string>

#include "facecap/sim/virtual_rig.h"

namespace facecap::sim {

// Adds the sim backend to the device registry (devices/backend.h).
void register_sim_backend();

// The rig's options a sim://rig URI asks for (seed, size, noise). Throws facecap::Error (usage,
// device_not_found) as opening it would.
SimOptions sim_options_from_uri(const std::string& uri);

}  // namespace facecap::sim
