// Training-time input augmentation beyond MODEL.md §7 (docs/training.md, "Beyond MODEL.md §7"):
// per-column Gaussian noise (TrainOptions::input_noise, text_noise, feature_noise) and feature
// dropout (feature_dropout), applied to the four scaled streams of a batch after MixUp.
//   auto aug = InputAugmentation::from(opt, data.schema);   // error: a feature_noise name
//   aug->apply(xb);   // xb: a, p, s, i batch tensors [batch, dim]; draws from torch's RNG
// Thread safety: immutable after construction; apply() uses the global torch generator.
#pragma once

#include <torch/torch.h>

#include <array>

#include "curbside/model/feature_schema.hpp"
#include "curbside/base/status.hpp"

namespace curbside::train {

struct TrainOptions;

class InputAugmentation {
 public:
  // Per column: feature_noise[name] if given, else text_noise for text_lsa_* columns if >= 0,
  // else the stream's input_noise. Refuses a feature_noise name the schema lacks, or a std that
  // is negative or not finite.
  static Result<InputAugmentation> from(const TrainOptions& opt, const FeatureSchema& schema);
  // Dropout first (a dropped input becomes its median, 0 after scaling), then noise on every
  // column, dropped or not, so the two options compose as they were tried.
  void apply(std::array<torch::Tensor, 4>& xb) const;
  // Noise std per column of stream j ([dim]); undefined when the stream gets none.
  const torch::Tensor& noise_sd(int j) const { return noise_sd_[static_cast<size_t>(j)]; }

 private:
  std::array<torch::Tensor, 4> noise_sd_;
  double dropout_ = 0.0;
};

}  // namespace curbside::train
