#include "curbside/train/weight_average.hpp"

#include <algorithm>
#include <stdexcept>

namespace curbside::train {

WeightAverage::WeightAverage(std::vector<torch::Tensor> params, double decay)
    : params_(std::move(params)), decay_(decay) {
  torch::NoGradGuard no_grad;
  average_.reserve(params_.size());
  for (const auto& p : params_) average_.push_back(p.detach().clone());
}

void WeightAverage::update(int64_t step) {
  const double d = std::min(decay_, static_cast<double>(1 + step) / static_cast<double>(10 + step));
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < params_.size(); ++i) average_[i].mul_(d).add_(params_[i].detach(), 1.0 - d);
}

void WeightAverage::swap() {
  torch::NoGradGuard no_grad;
  for (size_t i = 0; i < params_.size(); ++i) {
    torch::Tensor raw = params_[i].detach().clone();
    params_[i].copy_(average_[i]);
    average_[i] = raw;
  }
}

void WeightAverage::save(const std::string& path) const { torch::save(average_, path); }

void WeightAverage::load(const std::string& path) {
  std::vector<torch::Tensor> loaded;
  torch::load(loaded, path);
  if (loaded.size() != average_.size()) throw std::runtime_error(path + ": " + std::to_string(loaded.size()) + " tensors, expected " + std::to_string(average_.size()));
  for (size_t i = 0; i < loaded.size(); ++i) {
    if (!loaded[i].sizes().equals(average_[i].sizes())) throw std::runtime_error(path + ": tensor " + std::to_string(i) + " has another shape");
  }
  average_ = std::move(loaded);
}

}  // namespace curbside::train
