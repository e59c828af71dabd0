#pragma once
// A range finder made of a camera and a projector from different backends: a GigE Vision camera
// beside a display or DLP projector in a lab, or an aravis:// camera streaming the virtual rig's
// frames beside the virtual rig's projector (sim/gige_source.h).
//
// Such a camera knows nothing of the projector, so the pair tags frames on the host, the way the
// acquisition (structured_light/acquire.h) triggers them: with TriggerSource::software, every
// trigger_software() records the pattern the projector has lit at that moment, and the k-th frame
// to arrive since start() (good or damaged, as the camera's StreamStats count them) is the
// exposure of the k-th trigger and carries that pattern's index. A frame without a trigger of its
// own carries -1, so the acquisition refuses it rather than mis-decoding. With free_run or
// hardware triggers nothing ties a frame to a pattern, and pattern_index stays -1.
//
// Ownership: the pair owns both devices; the returned camera and projector share them, so either
// may be destroyed first. Threads: as Camera and Projector (one thread at a time).

#include <memory>

#include "facecap/devices/backend.h"

namespace facecap::devices {

RangeFinderDevices pair_range_finder(std::unique_ptr<Camera> camera, std::unique_ptr<Projector> projector);

}  // namespace facecap::devices
