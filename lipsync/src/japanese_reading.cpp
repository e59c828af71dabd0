#include "facecap/lipsync/japanese_reading.h"

#include <mecab.h>

#include <memory>
#include <sstream>
#include <vector>

#include "facecap/core/error.h"
#include "utf8_text.h"

namespace facecap::lipsync {

namespace {

// The IPA dictionary in UTF-8 as Debian's mecab-ipadic-utf8 installs it (scripts/debian-packages.txt).
constexpr const char* kDictionary = "/var/lib/mecab/dic/ipadic-utf8";
// IPA dictionary features: part of speech (4), conjugation (2), base form, reading, pronunciation.
constexpr std::size_t kPronunciationField = 8;

struct MecabDeleter {
  void operator()(mecab_t* m) const { mecab_destroy(m); }
};

std::unique_ptr<mecab_t, MecabDeleter> open_mecab() {
  const std::string args = std::string("-d ") + kDictionary;
  std::unique_ptr<mecab_t, MecabDeleter> mecab(mecab_new2(args.c_str()));
  if (!mecab)
    throw Error(ErrorKind::file_not_found, kDictionary,
                "MeCab cannot open its dictionary (install mecab-ipadic-utf8: scripts/setup.sh)");
  return mecab;
}

std::string pronunciation_of(const char* features) {
  std::vector<std::string> fields;
  std::istringstream in(features);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields.size() > kPronunciationField && fields[kPronunciationField] != "*" ? fields[kPronunciationField] : "";
}

// What the Japanese voice reads as written: kana, the prolonged-sound mark, digits, punctuation,
// spaces and symbols. Letters of any other script (Latin, kanji) it would hand to its English voice.
bool reads_as_written(char32_t c) {
  const bool ascii_letter = (c >= U'A' && c <= U'Z') || (c >= U'a' && c <= U'z');
  if (c < 0x80) return !ascii_letter;
  const bool kana = c >= 0x3041 && c <= 0x30ff;
  const bool cjk_punctuation = c >= 0x3000 && c <= 0x303f;
  const bool fullwidth_digit_or_punctuation = (c >= 0xff01 && c <= 0xff20) || (c >= 0xff3b && c <= 0xff40) ||
                                              (c >= 0xff5b && c <= 0xff65);
  const bool general_punctuation = c >= 0x2000 && c <= 0x206f;
  return kana || cjk_punctuation || fullwidth_digit_or_punctuation || general_punctuation;
}

bool all_read_as_written(const std::string& word) {
  const auto code_points = decode_utf8(word);
  if (!code_points) return false;
  for (char32_t c : *code_points)
    if (!reads_as_written(c)) return false;
  return true;
}

}  // namespace

std::string japanese_reading(const std::string& utf8_text, const std::string& subject) {
  if (!decode_utf8(utf8_text)) throw Error(ErrorKind::malformed, subject, "is not UTF-8 text");
  const auto mecab = open_mecab();
  const mecab_node_t* node = mecab_sparse_tonode(mecab.get(), utf8_text.c_str());
  if (!node) throw Error(ErrorKind::malformed, subject, std::string("MeCab cannot read it: ") + mecab_strerror(mecab.get()));
  std::string reading;
  for (; node; node = node->next) {
    if (node->stat == MECAB_BOS_NODE || node->stat == MECAB_EOS_NODE) continue;
    const std::string surface(node->surface, node->length);
    // MeCab drops the white space before a word; keep it so that the voice pauses where the text does.
    reading.append(node->rlength - node->length, ' ');
    const std::string spoken = pronunciation_of(node->feature);
    if (!spoken.empty()) {
      reading += spoken;
    } else if (all_read_as_written(surface)) {
      reading += surface;
    } else {
      throw Error(ErrorKind::malformed, subject,
                  "'" + surface + "' has no Japanese reading (espeak-ng would spell it out in English); write it in kana");
    }
  }
  return reading;
}

}  // namespace facecap::lipsync
