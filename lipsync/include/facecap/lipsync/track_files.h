#pragma once
// Timed speech units from the files of aligners and lip-sync tools (docs/formats.md, "Speech
// tracks"): pocketsphinx's JSON alignment (ARPAbet phones), Rhubarb Lip Sync's JSON and TSV
// (mouth shapes A-H, X) and a plain CSV of times and viseme names. Each reader gives a unit the
// position the user finds it at: its line in a TSV or CSV, its entry (counted from 1 in file
// order) in JSON. Every reader throws facecap::Error naming the file: file_not_found, malformed
// (with the line or entry) for what it cannot parse, a time that is not a finite number, a unit
// that ends before it starts, times that go backwards.

#include <filesystem>

#include "facecap/lipsync/phone_track.h"

namespace facecap::lipsync {

// pocketsphinx 5's JSON: one object per utterance and line, {"b": begin, "d": duration, "t":
// text, "w": [words {"b", "d", "t", "w": [phones {"b", "d", "t"}]}]}, times in seconds. The
// phones are the units (set arpabet); a file aligned to words only is refused (malformed: it has
// no phones; pocketsphinx writes them with -phone_align yes).
PhoneTrack read_pocketsphinx_json(const std::filesystem::path& path);

// Rhubarb's JSON: {"metadata": {"duration": s}, "mouthCues": [{"start", "end", "value"}]}.
PhoneTrack read_rhubarb_json(const std::filesystem::path& path);

// Rhubarb's TSV: "TIME<tab>SHAPE" per line, each shape held until the next line's time; the last
// line is the recording's end (Rhubarb writes a closed mouth there), kept as a unit of no length.
PhoneTrack read_rhubarb_tsv(const std::filesystem::path& path);

// A viseme CSV: "time,viseme" per line (an optional header row "time,viseme"; '#' comments and
// blank lines skipped), each viseme held until the next line's time, the last line the track's
// end as in Rhubarb's TSV. Visemes are canonical names of either set or "neutral" (set viseme).
PhoneTrack read_viseme_csv(const std::filesystem::path& path);

// Any of the above: .csv a viseme CSV, .tsv a Rhubarb TSV, .json pocketsphinx's or Rhubarb's by
// their keys; another extension by its first line. Throws facecap::Error (malformed) for a file
// that is none of them.
PhoneTrack read_track_file(const std::filesystem::path& path);

}  // namespace facecap::lipsync
