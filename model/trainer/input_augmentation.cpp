#include "model/trainer/input_augmentation.hpp"

#include <algorithm>
#include <string>
#include <vector>

#include "data/feature_table.hpp"
#include "model/trainer/trainer.hpp"

namespace curbside::train {

InputAugmentation InputAugmentation::from(const TrainOptions& opt, const FeatureSchema& schema) {
  InputAugmentation a;
  a.dropout_ = opt.feature_dropout;
  for (int j = 0; j < 4; ++j) {
    const auto stream = static_cast<Stream>(j);
    const int cols = schema.dim(stream);
    std::vector<float> sd(static_cast<size_t>(cols), static_cast<float>(opt.input_noise[static_cast<size_t>(j)]));
    if (stream == Stream::situational && opt.text_noise >= 0) {
      for (int c = 0; c < cols; ++c) {
        if (schema.feature(stream, c).name.rfind(data::kTextFeaturePrefix, 0) == 0) sd[static_cast<size_t>(c)] = static_cast<float>(opt.text_noise);
      }
    }
    if (std::any_of(sd.begin(), sd.end(), [](float x) { return x > 0; })) a.noise_sd_[static_cast<size_t>(j)] = torch::tensor(sd);
  }
  return a;
}

void InputAugmentation::apply(std::array<torch::Tensor, 4>& xb) const {
  for (size_t j = 0; j < xb.size(); ++j) {
    if (dropout_ > 0) xb[j] = xb[j] * torch::bernoulli(torch::full_like(xb[j], 1.0 - dropout_));
    if (noise_sd_[j].defined()) xb[j] = xb[j] + noise_sd_[j] * torch::randn_like(xb[j]);
  }
}

}  // namespace curbside::train
