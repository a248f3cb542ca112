#include "curbside/model/inference_types.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace curbside {
namespace {

std::string g4(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.4g", v);
  return buf;
}

// The shortest text that reads back as the same float: 1e+25, not 9.99999978e+24; 1000, not 1e+03.
std::string shortest(float v) {
  char buf[32];
  if (std::fabs(v) < 1e7f && v == std::nearbyint(v)) {
    std::snprintf(buf, sizeof(buf), "%.0f", static_cast<double>(v));
    return buf;
  }
  for (int digits = 1; digits <= 9; ++digits) {
    std::snprintf(buf, sizeof(buf), "%.*g", digits, static_cast<double>(v));
    if (std::strtof(buf, nullptr) == v) break;
  }
  return buf;
}

const char* nan_or_inf(float v) { return std::isnan(v) ? "NaN" : "infinite"; }

}  // namespace

std::string describe(const InputError& e) {
  const std::string s = to_string(e.stream);
  switch (e.problem) {
    case InputProblem::none:
      return "ok";
    case InputProblem::wrong_size:
      return s + " has " + std::to_string(e.got) + " values, expected " + std::to_string(e.expected);
    case InputProblem::non_finite:
      return s + "[" + std::to_string(e.index) + "] is " + nan_or_inf(e.value);
    case InputProblem::out_of_range: {
      // Four digits, unless they would round the excess away (1000.00006 > K = 1000).
      std::string scaled = g4(std::fabs(e.scaled));
      if (!(std::strtod(scaled.c_str(), nullptr) > e.bound)) scaled = shortest(std::fabs(e.scaled));
      return s + "[" + std::to_string(e.index) + "] = " + shortest(e.value) +
             " is out of range: |x - median| / iqr = " + scaled + " > K = " + shortest(e.bound);
    }
    case InputProblem::non_finite_output: {
      std::string name = "#" + std::to_string(e.index);
      if (e.index >= 0 && e.index < 8) {
        name = kOutputNames[e.index];
      } else if (e.index >= 8 && e.index < kNumOutputs) {
        name = "attention[" + std::to_string((e.index - 8) / 4) + "][" + std::to_string((e.index - 8) % 4) + "]";
      }
      return "output " + name + " is " + nan_or_inf(e.value) + " (inputs finite and in range)";
    }
  }
  return "unknown input error";
}

const char* to_string(AbstainReason r) noexcept {
  switch (r) {
    case AbstainReason::none:
      return "none";
    case AbstainReason::out_of_distribution:
      return "out_of_distribution";
    case AbstainReason::ambiguous:
      return "ambiguous";
  }
  return "?";
}

void set_rejected_outputs(PedestrianOutput& o) noexcept {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  o.logit = o.p_raw = o.p_cal = o.confidence = o.kl = o.kl_score = o.d2 = o.d2_cc = nan;
  o.kl_percentile = o.d2_percentile = o.d2_cc_percentile = nan;
  o.crossing = false;
  o.abstain = true;
  o.reason = AbstainReason::none;
  for (auto& row : o.attention) {
    for (float& a : row) a = nan;
  }
}

bool reject_non_finite_output(PedestrianOutput& o) noexcept {
  if (o.status != ErrorCode::ok) return false;
  const float scalars[8] = {o.logit, o.p_raw, o.p_cal, o.confidence, o.kl, o.kl_score, o.d2, o.d2_cc};
  int bad = -1;
  float value = 0.0f;
  for (int k = 0; k < kNumOutputs && bad < 0; ++k) {
    const float v = k < 8 ? scalars[k] : o.attention[(k - 8) / 4][(k - 8) % 4];
    if (!std::isfinite(v)) {
      bad = k;
      value = v;
    }
  }
  if (bad < 0) return false;
  o.status = ErrorCode::internal;
  o.error = InputError();
  o.error.problem = InputProblem::non_finite_output;
  o.error.index = bad;
  o.error.value = value;
  set_rejected_outputs(o);
  return true;
}

}  // namespace curbside
