#pragma once
// UTF-8 decoding for the text the synthesiser speaks: espeak-ng and MeCab are handed only text
// that decodes, and the Japanese reading checks each character's script.

#include <optional>
#include <string_view>
#include <vector>

namespace facecap::lipsync {

// The code points of `text`, or nothing when it is not well-formed UTF-8 (a stray continuation
// byte, a truncated or overlong sequence, a surrogate, a value past U+10FFFF). `bad_byte`, when
// given, receives the byte offset of the first bad sequence.
std::optional<std::vector<char32_t>> decode_utf8(std::string_view text, std::size_t* bad_byte = nullptr);

}  // namespace facecap::lipsync
