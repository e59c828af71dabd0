#pragma once
// One pocketsphinx 0.8 (5prealpha) decoder over Debian's US English model (pocketsphinx-en-us),
// kept quiet: its log goes nowhere, so stderr carries only facecap's own line (docs/errors.md).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

struct ps_decoder_s;
struct cmd_ln_s;

namespace facecap::lipsync {

// A word (or phone, or filler such as "<sil>") the decoder found, in frames of kFramesPerSecond.
struct DecodedSegment {
  std::string word;
  int first_frame = 0, last_frame = 0;  // inclusive
};

// The model's sample rate and frame rate (its feat.params and pocketsphinx's defaults).
inline constexpr int kModelSampleRate = 16000;
inline constexpr double kFramesPerSecond = 100;

class PocketsphinxDecoder {
 public:
  enum class Search { phone_loop, grammar };
  // phone_loop: every phone against the model's phone language model (en-us-phone.lm.bin);
  // grammar: a JSGF grammar given to decode(). Throws facecap::Error (file_not_found) when the
  // model is not installed.
  explicit PocketsphinxDecoder(Search search);
  ~PocketsphinxDecoder();
  PocketsphinxDecoder(const PocketsphinxDecoder&) = delete;
  PocketsphinxDecoder& operator=(const PocketsphinxDecoder&) = delete;

  // The pronunciations the dictionary (cmudict-en-us) holds for a lower-case word: "word",
  // "word(2)", ...; each a list of ARPAbet phones. Empty when it does not know the word.
  std::vector<std::vector<std::string>> pronunciations(const std::string& word);
  // Adds a dictionary word spoken as `phones` (ARPAbet, space-separated).
  void add_word(const std::string& word, const std::string& phones);
  // Decodes 16 kHz mono audio as one utterance, with `jsgf` as the grammar in Search::grammar; the
  // best path's segments, or nothing when no path reaches the grammar's end.
  std::optional<std::vector<DecodedSegment>> decode(const std::vector<std::int16_t>& samples,
                                                     const std::string& jsgf = {});

 private:
  cmd_ln_s* config_ = nullptr;
  ps_decoder_s* decoder_ = nullptr;
};

}  // namespace facecap::lipsync
