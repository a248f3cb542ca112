// Exponential moving average of a module's parameters over optimiser steps (Polyak averaging;
// docs/training.md, "Beyond MODEL.md §7"). The average is what selection scores and what the
// bundle ships when TrainOptions::ema_decay > 0; the optimiser keeps training the raw weights.
//   WeightAverage avg(module->parameters(), 0.998);
//   optim.step();  avg.update(step);          // after every optimiser step
//   avg.swap();  /* score or save the averaged weights */  avg.swap();
// Thread safety: none; use from the training thread only.
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <string>
#include <vector>

namespace curbside::train {

class WeightAverage {
 public:
  // Starts from the parameters' current values.
  WeightAverage(std::vector<torch::Tensor> params, double decay);

  // avg = d * avg + (1 - d) * param, with d = min(decay, (1 + step) / (10 + step)) so the first
  // steps are not weighed down by the initial weights (step is 0-based and global, so a resumed
  // run averages exactly as an uninterrupted one).
  void update(int64_t step);
  // Exchanges the parameters' values with the average's; calling it twice restores both.
  void swap();

  void save(const std::string& path) const;
  void load(const std::string& path);  // throws on a missing file or other shapes

 private:
  std::vector<torch::Tensor> params_;
  std::vector<torch::Tensor> average_;
  double decay_;
};

}  // namespace curbside::train
