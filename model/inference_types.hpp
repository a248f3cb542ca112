// The engine's per-pedestrian input view and output record. Outputs are fixed-size PODs so a
// batch can be answered with no heap allocation; a rejected row carries its error as a code
// plus a small fixed detail (stream, index), turned into text only off the hot path.
//   RawSample s{att.data(), 12, pos.data(), 10, sit.data(), 48};
//   if (out.status != ErrorCode::ok) log(describe(out.error));
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <string>

#include "curbside/base/status.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside {

// K: the largest |x - median| / iqr the engine accepts for a raw feature (the bundle's
// RobustScaler, iqr 0 read as 1); beyond it a row is refused as InputProblem::out_of_range.
// From the data model/default was trained on (docs/model.md, "Input range"):
//   curbside-synth --preset psi2 --seed 1 --out PSI2 && curbside-data extract PSI2 --out F
// then the max of |(x - median) / iqr| over F's windows with model/default's scaler: 6.97 on
// train (positional lateral_velocity_px), 6.03 on val, 17.07 on test (lateral_jitter_h, a window
// of the shifted family; 6.20 without it). K is ~58x the largest, far beyond any of its windows.
// K alone does not keep outputs finite (on model/default, many features at once beyond ~25
// IQRs overflow KL; one feature alone stays finite up to 1458): see reject_non_finite_output.
inline constexpr float kMaxScaledInput = 1000.0f;

// Raw (unscaled) primary streams of one pedestrian, in schema order. Views; not owned.
struct RawSample {
  const float* attention = nullptr;
  int n_attention = 0;
  const float* positional = nullptr;
  int n_positional = 0;
  const float* situational = nullptr;
  int n_situational = 0;
};

enum class InputProblem : uint8_t {
  none = 0,
  wrong_size,         // stream has `got` values, the model expects `expected`
  non_finite,         // stream[index] is NaN or ±inf (for interaction: the product overflowed)
  out_of_range,       // raw stream[index] = value has |value - median| / iqr = |scaled| > bound (= K)
  non_finite_output,  // inputs accepted, but output `index` (kOutputNames order) came out `value`
                      // (NaN or ±inf): the row is answered with status internal
};

struct InputError {
  InputProblem problem = InputProblem::none;
  Stream stream = Stream::attention;
  int index = -1;       // feature index within the stream (non_finite, out_of_range); output index
                        // (non_finite_output)
  int got = 0;          // received size (wrong_size)
  int expected = 0;     // expected size (wrong_size)
  float value = 0.0f;   // the offending raw value (non_finite, out_of_range) or output (non_finite_output)
  float scaled = 0.0f;  // (value - median) / iqr, as the engine computed it (out_of_range)
  float bound = 0.0f;   // the largest |scaled| accepted: kMaxScaledInput (out_of_range)
};

// Outputs in the order InputError::index counts them for non_finite_output: the 8 scalars,
// then attention[t][u] as 8 + 4t + u.
inline constexpr const char* kOutputNames[8] = {"logit", "p_raw",    "p_cal", "confidence",
                                                "kl",    "kl_score", "d2",    "d2_cc"};
inline constexpr int kNumOutputs = 8 + 16;

// "situational[3] is NaN", "positional has 9 values, expected 10",
// "positional[0] = 1e+25 is out of range: |x - median| / iqr = 3.6e+22 > K = 1000",
// "output kl is infinite (inputs finite and in range)". Allocates: not for the hot path.
[[nodiscard]] std::string describe(const InputError& e);

// Why an answered row abstains (docs/model.md, "Uncertainty"). Out of distribution wins when both
// hold: off the training distribution the probability itself is not calibrated.
enum class AbstainReason : uint8_t {
  none = 0,             // decided: CROSS / NO_CROSS (and every rejected row, which is no decision)
  out_of_distribution,  // d2_cc > calibration.abstain_threshold (MODEL.md §6)
  ambiguous,            // in distribution, |p_cal - calibration.threshold| < uncertainty.ambiguity_margin
};
[[nodiscard]] const char* to_string(AbstainReason r) noexcept;  // "none", "out_of_distribution", "ambiguous"

struct PedestrianOutput {
  ErrorCode status = ErrorCode::ok;  // ok; invalid_argument (input refused) or internal
                                     // (non_finite_output) with `error` set
  InputError error;
  float logit = 0.0f;       // §5; NaN when status != ok (as are all floats below)
  float p_raw = 0.0f;       // sigmoid(logit)
  float p_cal = 0.0f;       // sigmoid(logit / tau)
  bool crossing = false;    // p_cal >= threshold
  float confidence = 0.0f;  // max(p_cal, 1 - p_cal)
  float kl = 0.0f;          // §6
  float kl_score = 0.0f;    // sigmoid(kl)
  float d2 = 0.0f;          // class-agnostic Mahalanobis D²
  float d2_cc = 0.0f;       // class-conditional D² (min over classes)
  // Percentiles in [0, 1] of the bundle's reference distributions (uncertainty.quantiles,
  // QuantileTable::percentile): the fraction of reference windows with a score at most this one.
  float kl_percentile = 0.0f;
  float d2_percentile = 0.0f;
  float d2_cc_percentile = 0.0f;
  bool abstain = false;  // reason != none (true for rejected rows)
  AbstainReason reason = AbstainReason::none;
  float attention[4][4] = {};  // head-averaged cross-stream attention, rows sum to 1 (a,p,s,i)
};

// A rejected row's outputs: every float NaN, crossing false, abstain true with reason none
// (status and error are the caller's). Hot-path safe.
void set_rejected_outputs(PedestrianOutput& o) noexcept;

// The engine's last step for an answered row: if o.status is ok and any output float is not
// finite, o becomes a rejected row (status internal, error non_finite_output naming the first
// such output, outputs as set_rejected_outputs) and true is returned. Hot-path safe.
bool reject_non_finite_output(PedestrianOutput& o) noexcept;

struct InferOptions {
  bool want_mu = false;  // copy mu (d_z floats per pedestrian) into the workspace: Workspace::mu(b)
};

}  // namespace curbside
