#include "curbside/model/uncertainty_fit.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "curbside/model/model.hpp"

namespace curbside {
namespace {

// numpy "linear" quantile of sorted values (n >= 1).
double sorted_quantile(const std::vector<double>& v, double q) {
  const double h = static_cast<double>(v.size() - 1) * q;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// A placeholder section so that a bundle without one (or with a stale one) builds a Model; the
// engine's percentiles and ambiguity gate are not read by the fit.
UncertaintyReference placeholder() {
  UncertaintyReference u;
  u.split = "placeholder";
  u.n = 1;
  u.kl.knots = u.d2.knots = u.d2_cc.knots = {0.0f, 1.0f};
  return u;
}

}  // namespace

Result<UncertaintyFit> fit_uncertainty(const Bundle& bundle, const RawSample* samples, int64_t n,
                                       const UncertaintyFitOptions& o) {
  if (o.split.empty()) return invalid_argument("fit_uncertainty: split must name the reference split");
  if (!(o.decided_coverage > 0.0f && o.decided_coverage <= 1.0f)) {
    return invalid_argument("fit_uncertainty: decided_coverage " + std::to_string(o.decided_coverage) +
                            " must be in (0, 1]");
  }
  if (o.knots < kMinQuantileKnots || o.knots > kMaxQuantileKnots) {
    return invalid_argument("fit_uncertainty: knots " + std::to_string(o.knots) + " must be in " +
                            std::to_string(kMinQuantileKnots) + ".." + std::to_string(kMaxQuantileKnots));
  }
  if (o.batch < 1) return invalid_argument("fit_uncertainty: batch " + std::to_string(o.batch) + " must be >= 1");
  if (n < 0 || (n > 0 && samples == nullptr)) return invalid_argument("fit_uncertainty: no samples");

  Bundle b = bundle;
  b.config.uncertainty = placeholder();
  auto model = Model::from_bundle(b);
  if (!model) return model.status();
  auto ws = Workspace::create(**model, o.batch);
  if (!ws) return ws.status();

  UncertaintyFit fit;
  fit.rows = n;
  std::vector<double> kl, d2, d2_cc, margin_in;
  std::vector<PedestrianOutput> out(static_cast<std::size_t>(o.batch));
  const float abstain_threshold = b.config.calibration.abstain_threshold;
  const float decision_threshold = b.config.calibration.threshold;
  for (int64_t i0 = 0; i0 < n; i0 += o.batch) {
    const int rows = static_cast<int>(std::min<int64_t>(o.batch, n - i0));
    if ((*model)->infer(samples + i0, rows, *ws, out.data()) != ErrorCode::ok) {
      return internal_error("fit_uncertainty: the engine refused a batch of " + std::to_string(rows));
    }
    for (int r = 0; r < rows; ++r) {
      const PedestrianOutput& p = out[static_cast<std::size_t>(r)];
      if (p.status != ErrorCode::ok) {
        ++fit.refused;
        continue;
      }
      kl.push_back(p.kl);
      d2.push_back(p.d2);
      d2_cc.push_back(p.d2_cc);
      // The same comparisons as the engine's two gates, in float.
      if (p.d2_cc > abstain_threshold) {
        ++fit.out_of_distribution;
      } else {
        margin_in.push_back(std::fabs(p.p_cal - decision_threshold));
      }
    }
  }
  if (kl.empty()) {
    return invalid_argument("fit_uncertainty: none of the " + std::to_string(n) + " " + o.split +
                            " windows was answered ok: nothing to fit on");
  }
  UncertaintyReference& u = fit.reference;
  u.split = o.split;
  u.n = static_cast<int64_t>(kl.size());
  u.kl = QuantileTable::from_values(std::move(kl), o.knots);
  u.d2 = QuantileTable::from_values(std::move(d2), o.knots);
  u.d2_cc = QuantileTable::from_values(std::move(d2_cc), o.knots);
  u.decided_coverage = o.decided_coverage;
  u.ambiguity_margin = 0.0f;
  // Of the n_in windows in distribution, all but decided_coverage * n are to be ambiguous: the
  // margin is the quantile of their distances from the decision threshold that leaves that many
  // at or beyond it.
  const double n_in = static_cast<double>(margin_in.size());
  const double decided = static_cast<double>(o.decided_coverage) * static_cast<double>(u.n);
  if (n_in > decided) {
    std::sort(margin_in.begin(), margin_in.end());
    const auto q = static_cast<float>(sorted_quantile(margin_in, 1.0 - decided / n_in));
    u.ambiguity_margin = std::clamp(q, 0.0f, 1.0f);
    for (double m : margin_in) fit.ambiguous += static_cast<float>(m) < u.ambiguity_margin;
  }
  if (auto st = validate(u); !st.ok()) return internal_error("fit_uncertainty: " + st.message());
  return fit;
}

}  // namespace curbside
