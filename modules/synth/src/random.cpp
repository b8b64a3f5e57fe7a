#include <vector>

#include "random.hpp"

namespace rgbd::synth {

const float* gaussianTableData() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    Rng rng(0x5eed0fcafeULL);
    for (float& x : t) x = static_cast<float>(rng.gaussian());
    return t;
  }();
  return table.data();
}

}  // namespace rgbd::synth
