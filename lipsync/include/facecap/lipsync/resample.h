#pragma once
// Speech audio at another sample rate, through libsamplerate's band-limited sinc converter (so that
// a 22.05 kHz or 44.1 kHz clip reaches pocketsphinx's 16 kHz model without aliasing).

#include "facecap/lipsync/audio.h"

namespace facecap::lipsync {

// `audio` at `sample_rate` Hz: the same length in seconds (to a sample), clipped to 16 bits. The
// audio itself when it is at that rate already. Throws facecap::Error (malformed) for a rate that is
// not positive.
Audio resample(const Audio& audio, int sample_rate);

}  // namespace facecap::lipsync
