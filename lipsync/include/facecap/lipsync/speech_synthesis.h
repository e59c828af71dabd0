#pragma once
// Text spoken by espeak-ng, through its library: the audio and the phonemes with their times, as
// the synthesiser's own phoneme events report them while it speaks (no aligner in between).

#include <string>

#include "facecap/lipsync/audio.h"
#include "facecap/lipsync/phone_track.h"

namespace facecap::lipsync {

struct SpokenText {
  Audio audio;        // espeak-ng's output: 16-bit mono at its own rate (22050 Hz)
  PhoneTrack phones;  // set espeak, the language asked for, source "espeak-ng"; duration = the audio's
};

// Speaks UTF-8 text with espeak-ng's voice for `language`: "en" (the en-us voice, whose phonemes
// match cmudict's American English) or "ja". Japanese text may hold kana and kanji: it is first
// turned into its katakana pronunciation (japanese_reading.h), since espeak-ng's Japanese voice has
// no kanji readings. Units are espeak-ng's phoneme mnemonics ("h", "@", "oU", "t_s\") with pauses
// as "_" (Japanese adds "N\" for ん, "?" for っ and "_j" for the small ゃゅょ); each runs from
// its phoneme event to the next one, the last to the end of the audio, a pause before the first;
// together they cover the audio. A unit's position is its number in the track, from 1.
// Throws facecap::Error: malformed "the text is empty" (nothing but white space) or not UTF-8, or
// nothing in it espeak-ng can speak, or (Japanese) a word without a Japanese reading; usage naming
// --lang for a language other than "en" and "ja"; file_not_found when espeak-ng's data is missing.
// Errors name the flags of `facecap speak` that carry the arguments (--text, --lang). Calls from
// several threads take turns: espeak-ng's library speaks one text at a time.
SpokenText speak_text(const std::string& utf8_text, const std::string& language);

}  // namespace facecap::lipsync
