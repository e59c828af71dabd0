#pragma once
// Viseme weights over time with coarticulation, after Cohen and Massaro's dominance model (Cohen
// & Massaro 1993, "Modeling coarticulation in synthetic visual speech"): every key of a viseme
// track is a segment that pulls the mouth towards its viseme with a dominance
//     D(t) = alpha                                   inside the segment,
//     D(t) = alpha * exp(-(tau / T)^c)               tau seconds before or after it,
// (T the anticipation time before it, the carry-over time after it), and at every instant each
// viseme's weight is its segments' share of the summed dominance. Weights are continuous in time
// (no popping), never negative, and add up to at most one, the rest being the neutral.
// Dominance is measured from the segment's edges, not its centre, so a long vowel holds its full
// shape and a short one is reached as far as its neighbours let it. Bilabial closures (viseme_PP)
// and lip-teeth contact (viseme_FF) dominate strongly and reach little beyond themselves: the
// lips must meet, however short the phone, without closing the vowels around them.

#include <string>
#include <vector>

#include "facecap/lipsync/viseme_track.h"

namespace facecap::lipsync {

struct CoarticulationOptions {
  // Dominance magnitudes (the model's alpha) by kind of viseme.
  double vowel_dominance = 1.0;        // viseme_aa E ih oh ou, the Japanese a i u e o
  double consonant_dominance = 0.5;    // tongue and teeth consonants: their lips follow the vowels
  double lip_closure_dominance = 12.0;  // viseme_PP
  double lip_teeth_dominance = 3.0;    // viseme_FF
  double silence_dominance = 0.8;      // viseme_sil and the neutral
  // How far a segment's dominance reaches outside it (the model's T), seconds: before it (the
  // mouth anticipates what comes) and after it (it carries over what was).
  double anticipation_s = 0.05;
  double carryover_s = 0.035;
  double lip_contact_reach_s = 0.012;  // viseme_PP and viseme_FF, on both sides
  double exponent = 1.0;               // the model's c
  // The neutral's dominance everywhere, so that far from every segment the face rests.
  double rest_dominance = 1e-3;

  // False, with the reason in `error` (may be null), for a dominance or time that is not a
  // positive finite number, an exponent outside 0.5..4 or a rest dominance above one.
  bool IsValid(std::string* error) const;
};

// The weights of `model_targets` (the model's target names, in its order) at the frames t = f /
// fps, f = 0 .. ceil(duration * fps) - 1 (at least one frame), duration being the track's (at
// least its last key's end). Targets without keys (base faces, visemes the track does not use)
// stay at zero. Throws facecap::Error: usage for invalid options or a frame rate outside 1..1000,
// inconsistent for a key whose viseme is not among `model_targets` (fall_back_to_model first).
WeightTrack viseme_weights(const VisemeTrack& track, const std::vector<std::string>& model_targets, double fps,
                           const CoarticulationOptions& options = {});

}  // namespace facecap::lipsync
