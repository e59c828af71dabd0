#pragma once
// A timed sequence of speech units as an aligner, a synthesiser or a lip-sync tool gives them: the
// common input of the viseme mapping (viseme_map.h). Times are seconds from the start of the
// audio; units do not overlap and run in time order (validate_track).

#include <string>
#include <vector>

namespace facecap::lipsync {

// The alphabet a track's labels are in.
enum class PhoneSet {
  arpabet,  // CMU ARPAbet ("P", "AA1", "SIL"): pocketsphinx, cmudict; stress digits allowed
  espeak,   // espeak-ng's phoneme mnemonics for the track's language ("p", "A:", "@")
  rhubarb,  // Rhubarb Lip Sync's mouth shapes A-H and X
  viseme,   // the model's viseme names directly ("viseme_PP", "viseme_a"): a plain CSV track
};

struct TimedUnit {
  double start_s = 0;
  double end_s = 0;
  std::string label;  // in the track's PhoneSet
  int position = 0;   // where it came from in its source (line, or entry number), for errors
};

struct PhoneTrack {
  PhoneSet set = PhoneSet::arpabet;
  std::string language = "en";  // "en" or "ja": which espeak-ng table applies
  std::vector<TimedUnit> units;
  double duration_s = 0;        // the audio's length (at least the last unit's end)
  std::string source;           // the file or "espeak-ng", for errors
};

// Throws facecap::Error (malformed) naming the source and the unit's position when a time is not
// finite or negative, a unit ends before it starts, or a unit starts before the previous one ends
// (by more than a millisecond: aligners round).
void validate_track(const PhoneTrack& track);

}  // namespace facecap::lipsync
