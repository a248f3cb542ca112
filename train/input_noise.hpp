// Gaussian noise on the scaled inputs of a training batch, after MixUp (TrainOptions::input_noise;
// docs/training.md, "Beyond MODEL.md §7").
//   add_input_noise(xb, opt.input_noise);   // xb: a, p, s, i batch tensors [batch, dim]
// Thread safety: draws from LibTorch's global generator; use from the training thread only.
#pragma once

#include <torch/torch.h>

#include <array>

namespace curbside::train {

// xb[j] += sd[j] * N(0, 1), one draw per value, for each stream j whose sd (as float) is > 0;
// a stream with sd 0 is left exact and draws nothing, so the generator's sequence depends only
// on which streams get noise.
void add_input_noise(std::array<torch::Tensor, 4>& xb, const std::array<double, 4>& sd);

}  // namespace curbside::train
