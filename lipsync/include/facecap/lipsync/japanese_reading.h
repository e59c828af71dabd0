#pragma once
// Japanese text as the katakana it is pronounced as, for espeak-ng's Japanese voice.
//
// espeak-ng 1.51 (Debian bookworm) reads kana but has no readings for kanji: it spells each one
// out in English ("Chinese letter"), and it reads the particles は and へ as written (ha, he), not
// as spoken (wa, e). MeCab with the IPA dictionary (Debian's libmecab2 and mecab-ipadic-utf8)
// splits the text into words and gives each its pronunciation in katakana, which the voice reads
// as meant: 日本語を話します → ニホンゴヲハナシマス, こんにちは → コンニチワ.

#include <string>

namespace facecap::lipsync {

// The pronunciation of UTF-8 Japanese text in katakana, punctuation and numbers kept as written
// (the voice pauses at punctuation and reads digits itself). Throws facecap::Error: malformed
// naming `subject` when a word has no Japanese reading and is not kana, digits or punctuation
// (Latin letters, a kanji the dictionary lacks: the voice would spell it out in English);
// file_not_found when MeCab's dictionary is not installed.
std::string japanese_reading(const std::string& utf8_text, const std::string& subject);

}  // namespace facecap::lipsync
