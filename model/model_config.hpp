// The model's configuration: dimensions (MODEL.md §2-§6) and post-hoc calibration (§5, §6).
// Everything here travels in the bundle's model.json; nothing has a hidden code default except
// the documented MODEL.md defaults used by `default_dims()`.
//   ModelDims dims = default_dims(12, 10, 48, 12);   // d=128, h=4, L=2, ff=512, d_z=32
//   if (auto st = validate(dims); !st.ok()) ...
// Thread safety: plain values.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"
#include "curbside/model/quantile_table.hpp"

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

// Post-hoc calibration and selective prediction (MODEL.md §5, §6). abstain_threshold is the
// out-of-distribution gate of the two abstain reasons (AbstainReason, inference_types.hpp).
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

// Where MODEL.md is silent (docs/model.md, "Uncertainty"): the reference distribution of each
// anomaly score, which the engine publishes each score's percentile of, and the ambiguity gate,
// the second abstain reason. Fitted by fit_uncertainty (uncertainty_fit.hpp) on the reference
// split with the serving engine; model.json `uncertainty`.
struct UncertaintyReference {
  std::string split;            // the reference windows: "val" (a feature dataset's validation split)
  int64_t n = 0;                // windows answered ok in it, the population of every table and threshold
  QuantileTable kl, d2, d2_cc;  // the engine's kl, d2 and d2_cc over those windows
  // In distribution (d2_cc <= abstain_threshold) and |p_cal - calibration.threshold| <
  // ambiguity_margin: abstain, ambiguous (too close to the decision to call). Chosen so that
  // decided_coverage of the reference windows are decided (neither reason); in [0, 1].
  float ambiguity_margin = 0.0f;
  float decided_coverage = 0.8f;  // the target it was chosen for, in (0, 1]; model.json "coverage"

  bool empty() const noexcept { return kl.empty() && d2.empty() && d2_cc.empty(); }
};

// split non-empty, n >= 1, the three tables valid (validate(QuantileTable)), the threshold and
// coverage in range. Messages name the field ("uncertainty.quantiles.kl: 1 knots, ...").
[[nodiscard]] Status validate(const UncertaintyReference& u);

struct ModelConfig {
  ModelDims dims;
  Calibration calibration;
  UncertaintyReference uncertainty;
};

}  // namespace curbside
