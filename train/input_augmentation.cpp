#include "curbside/train/input_augmentation.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "curbside/data/feature_table.hpp"
#include "curbside/train/trainer.hpp"

namespace curbside::train {

namespace {

// Column names per stream a, p, s, i, the interaction stream's generated ("u*v").
std::array<std::vector<std::string>, 4> column_names(const FeatureSchema& schema) {
  std::array<std::vector<std::string>, 4> names;
  for (int j = 0; j < 4; ++j) {
    const auto stream = static_cast<Stream>(j);
    for (int c = 0; c < schema.dim(stream); ++c) {
      names[static_cast<size_t>(j)].push_back(stream == Stream::interaction ? schema.interaction_name(c) : schema.feature(stream, c).name);
    }
  }
  return names;
}

}  // namespace

Result<InputAugmentation> InputAugmentation::from(const TrainOptions& opt, const FeatureSchema& schema) {
  const auto names = column_names(schema);
  std::set<std::string> all;
  for (const auto& stream_names : names) all.insert(stream_names.begin(), stream_names.end());
  for (const auto& [name, sd] : opt.feature_noise) {
    if (!std::isfinite(sd) || sd < 0) {
      return invalid_argument("--feature-noise: " + name + ": expected a finite std >= 0, got " + std::to_string(sd));
    }
    if (all.count(name) == 0) return invalid_argument("--feature-noise: unknown feature '" + name + "' (not in the data's schema " + schema.version() + ")");
  }
  InputAugmentation a;
  a.dropout_ = opt.feature_dropout;
  for (int j = 0; j < 4; ++j) {
    const int cols = schema.dim(static_cast<Stream>(j));
    std::vector<float> sd(static_cast<size_t>(cols), static_cast<float>(opt.input_noise[static_cast<size_t>(j)]));
    for (int c = 0; c < cols; ++c) {
      const std::string& name = names[static_cast<size_t>(j)][static_cast<size_t>(c)];
      const auto named = opt.feature_noise.find(name);
      if (named != opt.feature_noise.end()) {
        sd[static_cast<size_t>(c)] = static_cast<float>(named->second);
      } else if (opt.text_noise >= 0 && name.rfind(data::kTextFeaturePrefix, 0) == 0) {
        sd[static_cast<size_t>(c)] = static_cast<float>(opt.text_noise);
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
