#pragma once
// Reading a TensorFlow.js weights manifest and its binary shards (the layout face-api's models ship
// in; docs/formats.md, "Landmark network weights"): a JSON list of groups, each naming its shard
// files and its tensors in storage order with shape, dtype and, for quantised tensors, the
// quantisation (uint8 or uint16 codes q, value = q * scale + min).

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace facecap::fusion {

// One tensor, dequantised to float, in the row-major order of its shape (TensorFlow's: a conv
// filter is [height, width, in, out]).
struct NetTensor {
  std::vector<int> shape;
  std::vector<float> values;
  std::size_t size() const { return values.size(); }
};

using NetWeights = std::map<std::string, NetTensor>;

// Reads `manifest` and the shards it names (paths relative to the manifest's folder). Throws
// facecap::Error: file_not_found (a shard missing), malformed (not a manifest, an unknown dtype, a
// shard shorter or longer than its tensors), naming the file.
NetWeights read_tfjs_weights(const std::filesystem::path& manifest);

}  // namespace facecap::fusion
