#include "facecap/fusion/tfjs_weights.h"

#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>

#include "facecap/core/error.h"
#include "facecap/core/file_io.h"

namespace facecap::fusion {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Far above face-api's largest model (a few MB), far below memory.
constexpr std::uintmax_t kMaxShardBytes = std::uintmax_t{256} << 20;
constexpr std::size_t kMaxTensorValues = std::size_t{64} << 20;

struct Encoding {
  std::size_t bytes = 4;  // per value as stored
  bool quantised = false;
  double scale = 1, min = 0;
};

Encoding encoding_of(const json& entry, const std::string& where) {
  Encoding e;
  if (entry.contains("quantization")) {
    const json& q = entry.at("quantization");
    const std::string dtype = q.at("dtype").get<std::string>();
    if (dtype == "uint8") e.bytes = 1;
    else if (dtype == "uint16") e.bytes = 2;
    else throw Error(ErrorKind::malformed, where, "quantisation dtype '" + dtype + "' is not uint8 or uint16");
    e.quantised = true;
    e.scale = q.at("scale").get<double>();
    e.min = q.at("min").get<double>();
    return e;
  }
  const std::string dtype = entry.at("dtype").get<std::string>();
  if (dtype != "float32") throw Error(ErrorKind::malformed, where, "dtype '" + dtype + "' is not float32");
  return e;
}

std::vector<int> shape_of(const json& entry, const std::string& where) {
  std::vector<int> shape = entry.at("shape").get<std::vector<int>>();
  std::size_t n = 1;
  for (int d : shape) {
    if (d <= 0) throw Error(ErrorKind::malformed, where, "a tensor dimension is not positive");
    n *= static_cast<std::size_t>(d);
    if (n > kMaxTensorValues) throw Error(ErrorKind::malformed, where, "a tensor is implausibly large");
  }
  return shape;
}

NetTensor decode(const std::string& bytes, std::size_t& offset, const std::vector<int>& shape, const Encoding& e,
                 const std::string& where) {
  std::size_t n = 1;
  for (int d : shape) n *= static_cast<std::size_t>(d);
  if (offset + n * e.bytes > bytes.size()) throw Error(ErrorKind::malformed, where, "its shards end inside a tensor");
  NetTensor t{shape, std::vector<float>(n)};
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + offset);
  for (std::size_t i = 0; i < n; ++i) {
    if (e.bytes == 4) {
      std::memcpy(&t.values[i], p + 4 * i, 4);  // little-endian, as TensorFlow.js writes and x86-64 reads
    } else {
      const unsigned q = e.bytes == 1 ? p[i] : unsigned(p[2 * i]) | unsigned(p[2 * i + 1]) << 8;
      t.values[i] = static_cast<float>(q * e.scale + e.min);
    }
  }
  offset += n * e.bytes;
  return t;
}

void read_group(const json& group, const fs::path& folder, const std::string& where, NetWeights& out) {
  std::string bytes;
  for (const json& path : group.at("paths")) bytes += read_file(folder / path.get<std::string>(), kMaxShardBytes);
  std::size_t offset = 0;
  for (const json& entry : group.at("weights")) {
    const std::string name = entry.at("name").get<std::string>();
    const std::string at = where + ": tensor '" + name + "'";
    const std::vector<int> shape = shape_of(entry, at);
    out[name] = decode(bytes, offset, shape, encoding_of(entry, at), where);
  }
  if (offset != bytes.size())
    throw Error(ErrorKind::malformed, where, "its shards hold " + std::to_string(bytes.size() - offset) +
                                                 " bytes more than its tensors");
}

}  // namespace

NetWeights read_tfjs_weights(const fs::path& manifest) {
  const std::string where = manifest.string();
  json groups;
  try {
    groups = json::parse(read_file(manifest));
  } catch (const json::exception& e) {
    throw Error(ErrorKind::malformed, where, std::string("not JSON: ") + e.what());
  }
  if (!groups.is_array() || groups.empty())
    throw Error(ErrorKind::malformed, where, "not a weights manifest (a list of weight groups)");
  NetWeights weights;
  try {
    for (const json& group : groups) read_group(group, manifest.parent_path(), where, weights);
  } catch (const json::exception& e) {
    throw Error(ErrorKind::malformed, where, std::string("not a weights manifest: ") + e.what());
  }
  return weights;
}

}  // namespace facecap::fusion
