#pragma once
// Which visemes a track's units show. Four tables, shipped in the code (docs/formats.md, "Viseme
// tables"), each giving the fifteen OVR visemes:
//   - CMU ARPAbet: cmudict's 39 phones (stress digits allowed), pocketsphinx's SIL and its
//     fillers (+NSN+, +SPN+), all silence;
//   - espeak-ng's phoneme mnemonics of its English and its Japanese voice, with espeak-ng's
//     language switches inside a track ("(en)" ... "(ja)", as its Japanese voice reads kanji);
//   - Rhubarb Lip Sync's mouth shapes A-H and X;
//   - viseme names themselves (a viseme CSV), of either set.
// A diphthong shows two visemes, its glide taking the last 40 % of the unit. A track for the
// Japanese six is mapped through the OVR visemes to the nearest of the six (viseme_fallback.h),
// its silence being the neutral.
//
//   PhoneTrack --to_visemes--> VisemeTrack --fall_back_to_model--> keys the model has

#include "facecap/lipsync/phone_track.h"
#include "facecap/lipsync/viseme_fallback.h"
#include "facecap/lipsync/viseme_track.h"

namespace facecap::lipsync {

// The visemes of `track` in `set`, one key per unit (two for a diphthong; none for espeak-ng's
// language switches), in time order. Throws facecap::Error (malformed) naming the track's source
// and the unit's position for a label its table does not know, a language without an espeak-ng
// table, and the times validate_track refuses.
VisemeTrack to_visemes(const PhoneTrack& track, VisemeSet set);

}  // namespace facecap::lipsync
