#include "curbside/train/input_noise.hpp"

namespace curbside::train {

void add_input_noise(std::array<torch::Tensor, 4>& xb, const std::array<double, 4>& sd) {
  for (size_t j = 0; j < xb.size(); ++j) {
    // The batch is float32: the std is applied as the float it rounds to.
    const float s = static_cast<float>(sd[j]);
    if (s > 0) xb[j] = xb[j] + s * torch::randn_like(xb[j]);
  }
}

}  // namespace curbside::train
