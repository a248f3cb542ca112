// A plain, obviously-correct implementation of MODEL.md §1-§6 in double precision: naive loops
// straight over the bundle's named tensors, one sample at a time, sharing no code with the
// engine. It produces the golden expected outputs and is the oracle of the engine's tests. Slow.
//   auto r = reference_forward(bundle, att, pos, sit);   // Result<ReferenceOutput>
// Thread safety: pure function.
#pragma once

#include <vector>

#include "curbside/model/bundle.hpp"
#include "curbside/model/inference_types.hpp"

namespace curbside {

struct ReferenceOutput {
  double logit = 0, p_raw = 0, p_cal = 0;
  bool crossing = false;
  double confidence = 0, kl = 0, kl_score = 0, d2 = 0, d2_cc = 0;
  double kl_percentile = 0, d2_percentile = 0, d2_cc_percentile = 0;  // of the bundle's uncertainty tables
  bool abstain = false;
  AbstainReason reason = AbstainReason::none;
  double attention[4][4] = {};
  std::vector<double> mu;
};

// invalid_argument naming stream and index for wrong sizes / non-finite raw values.
[[nodiscard]] Result<ReferenceOutput> reference_forward(const Bundle& bundle, const std::vector<float>& attention,
                                                        const std::vector<float>& positional,
                                                        const std::vector<float>& situational);

}  // namespace curbside
