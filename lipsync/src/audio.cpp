#include "facecap/lipsync/audio.h"

#include <algorithm>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::lipsync {
namespace fs = std::filesystem;

namespace {

std::uint32_t le32(const std::string& b, std::size_t at) {
  return std::uint32_t(std::uint8_t(b[at])) | std::uint32_t(std::uint8_t(b[at + 1])) << 8 |
         std::uint32_t(std::uint8_t(b[at + 2])) << 16 | std::uint32_t(std::uint8_t(b[at + 3])) << 24;
}
std::uint16_t le16(const std::string& b, std::size_t at) {
  return std::uint16_t(std::uint8_t(b[at]) | std::uint8_t(b[at + 1]) << 8);
}
void put32(std::string& b, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b.push_back(char((v >> (8 * i)) & 0xff));
}
void put16(std::string& b, std::uint16_t v) {
  b.push_back(char(v & 0xff));
  b.push_back(char(v >> 8));
}

struct Format {
  int channels = 0, sample_rate = 0, bits = 0;
};

// Mixes the PCM frames down to mono 16-bit.
std::vector<std::int16_t> mono_samples(const std::string& b, std::size_t at, std::size_t bytes, const Format& f) {
  const std::size_t frame = std::size_t(f.channels) * std::size_t(f.bits / 8);
  std::vector<std::int16_t> out(bytes / frame);
  for (std::size_t i = 0; i < out.size(); ++i) {
    long sum = 0;
    for (int c = 0; c < f.channels; ++c) {
      const std::size_t p = at + i * frame + std::size_t(c) * std::size_t(f.bits / 8);
      sum += f.bits == 16 ? long(std::int16_t(le16(b, p))) : (long(std::uint8_t(b[p])) - 128) * 256;
    }
    out[i] = std::int16_t(sum / f.channels);
  }
  return out;
}

}  // namespace

Audio read_wav(const fs::path& path) {
  const std::string b = read_file(path);
  const std::string name = path.string();
  if (b.size() < 12 || b.compare(0, 4, "RIFF") != 0 || b.compare(8, 4, "WAVE") != 0)
    throw Error(ErrorKind::malformed, name, "is not audio (no RIFF WAVE header at byte 0)");
  Format f;
  for (std::size_t at = 12; at + 8 <= b.size();) {
    const std::string id = b.substr(at, 4);
    const std::size_t size = le32(b, at + 4), body = at + 8;
    if (body + size > b.size() && id != "data")
      throw Error(ErrorKind::malformed, name, "is not audio: chunk '" + id + "' at byte " + std::to_string(at) + " is truncated");
    if (id == "fmt " && size >= 16) {
      if (le16(b, body) != 1) throw Error(ErrorKind::malformed, name, "is not PCM audio (compressed WAVE formats are not read)");
      f = {le16(b, body + 2), int(le32(b, body + 4)), le16(b, body + 14)};
      if (f.channels < 1 || f.sample_rate < 1 || (f.bits != 8 && f.bits != 16))
        throw Error(ErrorKind::malformed, name, "holds " + std::to_string(f.bits) + "-bit audio (8 or 16 bit PCM is read)");
    } else if (id == "data") {
      if (f.channels == 0) throw Error(ErrorKind::malformed, name, "is not audio: its data comes before its format");
      const std::size_t bytes = std::min(size, b.size() - body);  // a writer that died leaves the size unfinished
      return {f.sample_rate, mono_samples(b, body, bytes, f)};
    }
    at = body + size + (size & 1);
  }
  throw Error(ErrorKind::malformed, name, "is not audio (no data chunk)");
}

void write_wav(const fs::path& path, const Audio& audio) {
  std::string b = "RIFF";
  const std::uint32_t data = std::uint32_t(audio.samples.size() * 2);
  put32(b, 36 + data);
  b += "WAVEfmt ";
  put32(b, 16);
  put16(b, 1);
  put16(b, 1);
  put32(b, std::uint32_t(audio.sample_rate));
  put32(b, std::uint32_t(audio.sample_rate * 2));
  put16(b, 2);
  put16(b, 16);
  b += "data";
  put32(b, data);
  const std::size_t header = b.size();
  b.resize(header + data);
  for (std::size_t i = 0; i < audio.samples.size(); ++i) {
    b[header + 2 * i] = char(audio.samples[i] & 0xff);
    b[header + 2 * i + 1] = char((audio.samples[i] >> 8) & 0xff);
  }
  write_file_atomic(path, b);
}

}  // namespace facecap::lipsync
