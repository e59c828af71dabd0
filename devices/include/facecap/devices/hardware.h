#pragma once
// The backends that talk to real devices, plus replay://, registered in one call at start-up.

namespace facecap::devices {

// Registers aravis://, v4l2://, libcamera:// and replay:// (register_backend, backend.h).
// Calling it again replaces them with fresh instances. Not thread-safe: call at start-up.
void register_hardware_backends();

}  // namespace facecap::devices
