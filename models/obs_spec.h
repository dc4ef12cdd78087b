// The observation and action specs of a policy: which keys it reads, in which per-step shape and
// dtype, and what it emits. The exporter and evaluator enumerate them to feed the policy.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace cec::models {

// One observation key as the policy reads it: per-step shape (images CHW) and dtype ("uint8" or
// "float32"). 3-D keys are images for the configured image encoder; 1-D keys are low-dim vectors.
struct ObsKeySpec {
  std::string key;
  std::vector<int64_t> shape;
  std::string dtype = "uint8";

  bool is_image() const { return shape.size() == 3; }
  bool is_low_dim() const { return shape.size() == 1; }

  template <class V>
  void fields(V& v) {
    v("key", key);
    v("shape", shape);
    v("dtype", dtype);
  }
};

struct ActionSpec {
  bool discrete = true;
  int64_t n_actions = 0;   // discrete: actions are int64 in [0, n_actions)
  int64_t action_dim = 0;  // continuous: actions are float32 [action_dim] in [-1, 1]
};

}  // namespace cec::models
