// The engine's per-pedestrian input view and output record. Outputs are fixed-size PODs so a
// batch can be answered with no heap allocation; a rejected row carries its error as a code
// plus a small fixed detail (stream, index), turned into text only off the hot path.
//   RawSample s{att.data(), 12, pos.data(), 10, sit.data(), 48};
//   if (out.status != ErrorCode::ok) log(describe(out.error));
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <string>

#include "model/feature_schema.hpp"
#include "model/status.hpp"

namespace curbside {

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
  wrong_size,  // stream has `got` values, the model expects `expected`
  non_finite,  // stream[index] is NaN or ±inf (for interaction: the product overflowed)
};

struct InputError {
  InputProblem problem = InputProblem::none;
  Stream stream = Stream::attention;
  int index = -1;     // feature index within the stream (non_finite)
  int got = 0;        // received size (wrong_size)
  int expected = 0;   // expected size (wrong_size)
  float value = 0.0f; // the offending value (non_finite)
};

// "situational[3] is NaN", "positional has 9 values, expected 10". Allocates: not for the hot path.
[[nodiscard]] std::string describe(const InputError& e);

struct PedestrianOutput {
  ErrorCode status = ErrorCode::ok;  // ok, or invalid_argument with `error` set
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
  bool abstain = false;     // d2_cc > abstain_threshold (true for rejected rows)
  float attention[4][4] = {};  // head-averaged cross-stream attention, rows sum to 1 (a,p,s,i)
};

struct InferOptions {
  bool want_mu = false;  // copy mu (d_z floats per pedestrian) into the workspace: Workspace::mu(b)
};

}  // namespace curbside
