#pragma once
// The nearest viseme a set or a model has, by a stated likeness of mouths. Every viseme of both
// sets, and the neutral (the rest face, all targets at zero), is placed by three features of its
// mouth, each 0..1: how far the lips are apart, how far they are spread sideways, how far they
// are rounded and pushed forward (docs/formats.md, "Viseme tables"). The nearest of some
// candidates is the one at the smallest Euclidean distance. The same table turns the fifteen OVR
// visemes into the Japanese six and back (viseme_map.h), and gives a model that lacks a viseme
// the nearest one it has.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "facecap/lipsync/viseme_track.h"

namespace facecap::lipsync {

// The rest face as a key's viseme: every target at zero. It is the Japanese set's silence and
// the last resort of a model without visemes. Spelled as blend's kNeutral.
inline constexpr std::string_view kRestViseme = "neutral";

// The canonical names of a set's visemes (blend/expressions.h), in the set's order.
std::vector<std::string> viseme_names(VisemeSet set);

// True for a canonical viseme name of either set and for the neutral.
bool is_viseme_name(std::string_view name);

// Of `candidates`, the one nearest to `viseme` (a name is_viseme_name accepts); names that are
// not visemes are passed over, and the neutral is always a candidate. `viseme` itself when it is
// among them.
std::string nearest_viseme(std::string_view viseme, const std::vector<std::string>& candidates);

// The set to map a track to for a model: the one of which the model has the larger share, so that a
// Japanese sentence on a model of the fifteen OVR visemes keeps its consonants (and an English one
// on a Japanese plan's model maps straight to its six); on a tie (all of both, or none) the
// language's own, japanese6 for "ja", ovr15 otherwise.
VisemeSet viseme_set_for_model(const std::vector<std::string>& model_targets, const std::string& language);

// What fall_back_to_model replaced.
struct VisemeFallback {
  std::map<std::string, std::string> replaced;  // a viseme the model lacks -> the one shown for it
  // One line for the user, empty when nothing was replaced: "the model has no viseme_TH (shown as
  // viseme_DD), viseme_sil (shown as the neutral)".
  std::string report() const;
};

// The track with each key whose viseme is not among `model_targets` given the nearest viseme the
// model has (the neutral when it has none). `out` (may be null) receives what was replaced.
VisemeTrack fall_back_to_model(const VisemeTrack& track, const std::vector<std::string>& model_targets,
                               VisemeFallback* out);

}  // namespace facecap::lipsync
