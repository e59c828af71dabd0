#include "transcript_grammar.h"

#include <cctype>

namespace facecap::lipsync {

namespace {
constexpr const char* kPhoneWordPrefix = "ph_";
}

const std::vector<std::string>& arpabet_phones() {
  static const std::vector<std::string> phones = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D",  "DH",
                                                  "EH", "ER", "EY", "F",  "G",  "HH", "IH", "IY", "JH", "K",
                                                  "L",  "M",  "N",  "NG", "OW", "OY", "P",  "R",  "S",  "SH",
                                                  "T",  "TH", "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH"};
  return phones;
}

std::string phone_word(const std::string& phone) { return kPhoneWordPrefix + phone; }

std::string phone_of_word(const std::string& word) {
  const std::string prefix = kPhoneWordPrefix;
  return word.compare(0, prefix.size(), prefix) == 0 ? word.substr(prefix.size()) : std::string();
}

std::vector<std::string> transcript_words(const std::string& transcript) {
  std::vector<std::string> words(1);
  for (char c : transcript) {
    const auto u = static_cast<unsigned char>(c);
    // Bytes of UTF-8 sequences stay in the word: such a word is not in cmudict and becomes any phones.
    if (std::isalnum(u) || c == '\'' || u >= 0x80) {
      words.back().push_back(char(std::tolower(u)));
    } else if (!words.back().empty()) {
      words.emplace_back();
    }
  }
  if (words.back().empty()) words.pop_back();
  return words;
}

std::string phone_grammar(const std::vector<WordPronunciations>& words) {
  std::string any_phone = "(";
  for (const std::string& phone : arpabet_phones()) any_phone += (any_phone.size() > 1 ? " | " : "") + phone_word(phone);
  any_phone += ")";
  std::string grammar = "#JSGF V1.0;\ngrammar transcript;\npublic <utterance> =";
  for (const WordPronunciations& word : words) {
    if (word.empty()) {
      grammar += " " + any_phone + "+";
      continue;
    }
    grammar += " (";
    for (std::size_t i = 0; i < word.size(); ++i) {
      grammar += i ? " |" : "";
      for (const std::string& phone : word[i]) grammar += " " + phone_word(phone);
    }
    grammar += ")";
  }
  return grammar + ";\n";
}

}  // namespace facecap::lipsync
