#include "utf8_text.h"

namespace facecap::lipsync {

namespace {

// The length of the sequence a lead byte starts, or 0 for a byte that cannot lead one.
int sequence_length(unsigned char lead) {
  if (lead < 0x80) return 1;
  if (lead >= 0xc2 && lead <= 0xdf) return 2;
  if (lead >= 0xe0 && lead <= 0xef) return 3;
  if (lead >= 0xf0 && lead <= 0xf4) return 4;
  return 0;
}

char32_t smallest_of_length(int length) { return length == 2 ? 0x80 : length == 3 ? 0x800 : 0x10000; }

}  // namespace

std::optional<std::vector<char32_t>> decode_utf8(std::string_view text, std::size_t* bad_byte) {
  std::vector<char32_t> out;
  for (std::size_t at = 0; at < text.size();) {
    const auto lead = static_cast<unsigned char>(text[at]);
    const int length = sequence_length(lead);
    bool ok = length > 0 && at + std::size_t(length) <= text.size();
    char32_t c = length == 1 ? lead : char32_t(lead & (0x3f >> (length - 1)));
    for (int i = 1; ok && i < length; ++i) {
      const auto next = static_cast<unsigned char>(text[at + std::size_t(i)]);
      ok = (next & 0xc0) == 0x80;
      c = (c << 6) | (next & 0x3f);
    }
    ok = ok && (length == 1 || c >= smallest_of_length(length)) && c <= 0x10ffff && !(c >= 0xd800 && c <= 0xdfff);
    if (!ok) {
      if (bad_byte) *bad_byte = at;
      return std::nullopt;
    }
    out.push_back(c);
    at += std::size_t(length);
  }
  return out;
}

}  // namespace facecap::lipsync
