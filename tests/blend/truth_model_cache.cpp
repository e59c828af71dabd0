#include "truth_model_cache.h"

#include <map>
#include <memory>
#include <mutex>
#include <utility>

#include "facecap/sim/truth_model.h"

namespace facecap::test {

const blend::Model& cached_truth_model(int texture_size, bool with_visemes) {
  static std::mutex mutex;
  static std::map<std::pair<int, bool>, std::unique_ptr<const blend::Model>> models;
  const std::lock_guard lock(mutex);
  auto& slot = models[{texture_size, with_visemes}];
  if (!slot) {
    sim::TruthModelOptions options;
    options.texture_size = texture_size;
    options.with_visemes = with_visemes;
    slot = std::make_unique<const blend::Model>(sim::make_truth_model(options));
  }
  return *slot;
}

}  // namespace facecap::test
