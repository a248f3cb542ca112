// The model's configuration: dimensions (MODEL.md §2-§6) and post-hoc calibration (§5, §6).
// Everything here travels in the bundle's model.json; nothing has a hidden code default except
// the documented MODEL.md defaults used by `default_dims()`.
//   ModelDims dims = default_dims(12, 10, 48, 12);   // d=128, h=4, L=2, ff=512, d_z=32
//   if (auto st = validate(dims); !st.ok()) ...
// Thread safety: plain values.
#pragma once

#include <array>

#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside {

struct ModelDims {
  int d = 0;       // hidden size
  int heads = 0;   // attention heads h; d % h == 0
  int layers = 0;  // transformer encoder layers L (>= 0)
  int ff = 0;      // feed-forward width (MODEL.md default 4d)
  int d_z = 0;     // latent size of the uncertainty head
  // Input width of each stream in Stream order (att, pos, sit, int); int = number of pairs.
  std::array<int, kNumStreams> in{};

  int input_dim(Stream s) const noexcept { return in[static_cast<int>(s)]; }
  bool operator==(const ModelDims& o) const noexcept {
    return d == o.d && heads == o.heads && layers == o.layers && ff == o.ff && d_z == o.d_z && in == o.in;
  }
};

// MODEL.md defaults: d = 128, h = 4, L = 2, ff = 4d, d_z = 32.
ModelDims default_dims(int n_att, int n_pos, int n_sit, int n_int);

// d > 0, d % heads == 0, d % 4 == 0 (the head uses d/2 and d/4), ff > 0, d_z > 0, L >= 0, every
// input width > 0. The message names the offending field ("dims.heads: 3 does not divide d = 128").
[[nodiscard]] Status validate(const ModelDims& dims);

// Post-hoc calibration and selective prediction (MODEL.md §5, §6).
struct Calibration {
  float tau = 1.0f;                // temperature: p_cal = sigmoid(logit / tau); > 0
  float threshold = 0.5f;          // crossing = p_cal >= threshold; in [0, 1]
  float abstain_threshold = 0.0f;  // abstain = D2_cc > abstain_threshold
  float target_coverage = 0.9f;    // coverage at which abstain_threshold was chosen; in (0, 1]
  // Ridge added to the Ledoit-Wolf covariances before inversion (documentation: the precision
  // matrices in the weights already include it). lambda for Σ, class_lambda for the tied Σ_c.
  double maha_lambda = 0.0;
  double maha_class_lambda = 0.0;
};

[[nodiscard]] Status validate(const Calibration& c);

struct ModelConfig {
  ModelDims dims;
  Calibration calibration;
};

}  // namespace curbside
