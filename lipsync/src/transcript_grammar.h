#pragma once
// A transcript as a pocketsphinx grammar whose words are phones, so that decoding it aligns every
// phone of the transcript (pocketsphinx 0.8's grammar search reports only the words it passes).

#include <string>
#include <vector>

namespace facecap::lipsync {

// The 39 phones of cmudict and pocketsphinx's US English model.
const std::vector<std::string>& arpabet_phones();
// The grammar word that stands for an ARPAbet phone ("P" -> "ph_P"), and back: the phone, or empty
// for a word that is not one (a filler such as "<sil>").
std::string phone_word(const std::string& phone);
std::string phone_of_word(const std::string& word);

// The transcript's words, lower case, with letters, digits and apostrophes kept and everything
// else a separator ("Hello, world!" -> hello world).
std::vector<std::string> transcript_words(const std::string& transcript);

// One entry per transcript word: its pronunciations (lists of ARPAbet phones), or none when the
// dictionary lacks it (the grammar then lets it be one or more of any phone).
using WordPronunciations = std::vector<std::vector<std::string>>;
// A JSGF grammar: the words in order, each one of its pronunciations in phone words.
std::string phone_grammar(const std::vector<WordPronunciations>& words);

}  // namespace facecap::lipsync
