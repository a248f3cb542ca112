#include "curbside/model/model_config.hpp"

#include <cmath>
#include <string>

namespace curbside {

ModelDims default_dims(int n_att, int n_pos, int n_sit, int n_int) {
  ModelDims m;
  m.d = 128;
  m.heads = 4;
  m.layers = 2;
  m.ff = 4 * m.d;
  m.d_z = 32;
  m.in = {n_att, n_pos, n_sit, n_int};
  return m;
}

Status validate(const ModelDims& m) {
  auto bad = [](const std::string& field, int v, const std::string& why) {
    return invalid_argument("dims." + field + ": " + std::to_string(v) + " " + why);
  };
  if (m.d <= 0) return bad("d", m.d, "must be positive");
  if (m.d % 4 != 0) return bad("d", m.d, "must be a multiple of 4 (the head uses d/2 and d/4)");
  if (m.heads <= 0) return bad("heads", m.heads, "must be positive");
  if (m.d % m.heads != 0) return bad("heads", m.heads, "does not divide d = " + std::to_string(m.d));
  if (m.layers < 0) return bad("layers", m.layers, "must be >= 0");
  if (m.ff <= 0) return bad("ff", m.ff, "must be positive");
  if (m.d_z <= 0) return bad("d_z", m.d_z, "must be positive");
  for (int s = 0; s < kNumStreams; ++s) {
    if (m.in[s] <= 0) {
      return bad(std::string("in.") + short_name(static_cast<Stream>(s)), m.in[s], "must be positive");
    }
  }
  return Status();
}

Status validate(const Calibration& c) {
  auto bad = [](const std::string& field, double v, const std::string& why) {
    return invalid_argument("calibration." + field + ": " + std::to_string(v) + " " + why);
  };
  if (!std::isfinite(c.tau) || c.tau <= 0.0f) return bad("tau", c.tau, "must be finite and > 0");
  if (!std::isfinite(c.threshold) || c.threshold < 0.0f || c.threshold > 1.0f) {
    return bad("threshold", c.threshold, "must be in [0, 1]");
  }
  if (!std::isfinite(c.abstain_threshold)) return bad("abstain_threshold", c.abstain_threshold, "must be finite");
  if (!std::isfinite(c.target_coverage) || c.target_coverage <= 0.0f || c.target_coverage > 1.0f) {
    return bad("target_coverage", c.target_coverage, "must be in (0, 1]");
  }
  if (!std::isfinite(c.maha_lambda) || c.maha_lambda < 0.0) return bad("maha_lambda", c.maha_lambda, "must be >= 0");
  if (!std::isfinite(c.maha_class_lambda) || c.maha_class_lambda < 0.0) {
    return bad("maha_class_lambda", c.maha_class_lambda, "must be >= 0");
  }
  return Status();
}

Status validate(const UncertaintyReference& u) {
  if (u.split.empty()) return invalid_argument("uncertainty.split: must name the reference split");
  if (u.n < 1) return invalid_argument("uncertainty.n: " + std::to_string(u.n) + " must be >= 1");
  CURBSIDE_RETURN_IF_ERROR(validate(u.kl, "uncertainty.quantiles.kl"));
  CURBSIDE_RETURN_IF_ERROR(validate(u.d2, "uncertainty.quantiles.d2"));
  CURBSIDE_RETURN_IF_ERROR(validate(u.d2_cc, "uncertainty.quantiles.d2_cc"));
  if (!std::isfinite(u.ambiguity_margin) || u.ambiguity_margin < 0.0f || u.ambiguity_margin > 1.0f) {
    return invalid_argument("uncertainty.ambiguity.margin: " + std::to_string(u.ambiguity_margin) +
                            " must be in [0, 1] (a distance of p_cal from the decision threshold)");
  }
  if (!std::isfinite(u.decided_coverage) || u.decided_coverage <= 0.0f || u.decided_coverage > 1.0f) {
    return invalid_argument("uncertainty.ambiguity.coverage: " + std::to_string(u.decided_coverage) +
                            " must be in (0, 1]");
  }
  return Status();
}

}  // namespace curbside
