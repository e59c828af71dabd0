#pragma once
// Speech audio aligned into timed ARPAbet phones by pocketsphinx (Debian's 0.8 library with its US
// English model, pocketsphinx-en-us), with or without the words that are spoken.

#include <optional>
#include <string>

#include "facecap/lipsync/audio.h"
#include "facecap/lipsync/phone_track.h"

namespace facecap::lipsync {

// The phones of `audio` (any sample rate; resampled to the model's 16 kHz), set arpabet without
// stress digits ("P", "AA"), "SIL" for silence and noise, every unit's position its number from 1,
// the duration the audio's, source "pocketsphinx".
// With a transcript (English words; case and punctuation do not matter), the phones are the
// transcript's as cmudict pronounces them, aligned to the audio (a grammar of each word's
// pronunciations, silence allowed between words); a word cmudict lacks may be any phones. Without
// one, pocketsphinx's phone loop finds the phones from the sound alone (less sure: phones may be
// missed or taken for their neighbours; and slower, about twice the audio's length on one core,
// where an alignment takes a twentieth of it: bench/speech_bench.cpp).
// Throws facecap::Error: malformed naming --audio for audio that is empty or has no rate, naming
// --transcript for a transcript with no words or one that cannot be aligned with the audio;
// file_not_found when the model is not installed.
PhoneTrack align_audio(const Audio& audio, const std::optional<std::string>& transcript);

}  // namespace facecap::lipsync
