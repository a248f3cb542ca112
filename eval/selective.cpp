#include "curbside/eval/selective.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>

#include "curbside/eval/classification.hpp"

namespace curbside::eval {
namespace {

std::vector<size_t> order_ascending(const std::vector<double>& v) {
  std::vector<size_t> idx(v.size());
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  return idx;
}

}  // namespace

ThresholdChoice search_threshold(const std::vector<double>& p, const std::vector<int>& label) {
  ThresholdChoice best;
  bool have = false;
  for (int k = 1; k <= 99; ++k) {
    const double t = k / 100.0;
    const Confusion c = confusion_at(p, label, t);
    const double f = f1(c), m = mcc(c);
    const bool better =
        !have || f > best.f1 ||
        (f == best.f1 && (m > best.mcc || (m == best.mcc && std::abs(t - 0.5) < std::abs(best.threshold - 0.5))));
    if (better) {
      best = {t, f, m};
      have = true;
    }
  }
  return best;
}

double quantile(std::vector<double> values, double q) {
  assert(!values.empty());
  std::sort(values.begin(), values.end());
  const double h = (static_cast<double>(values.size()) - 1) * std::clamp(q, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double accuracy_at_coverage(const std::vector<double>& uncertainty, const std::vector<int>& correct, double coverage) {
  assert(uncertainty.size() == correct.size());
  const auto idx = order_ascending(uncertainty);
  const size_t n = idx.size();
  size_t keep = static_cast<size_t>(std::ceil(coverage * static_cast<double>(n) - 1e-9));
  keep = std::clamp<size_t>(keep, n > 0 ? 1 : 0, n);
  if (keep == 0) return 0.0;
  size_t ok = 0;
  for (size_t i = 0; i < keep; ++i) ok += correct[idx[i]] != 0;
  return static_cast<double>(ok) / static_cast<double>(keep);
}

std::vector<RiskCoveragePoint> risk_coverage_curve(const std::vector<double>& uncertainty,
                                                   const std::vector<int>& correct) {
  assert(uncertainty.size() == correct.size());
  const auto idx = order_ascending(uncertainty);
  const size_t n = idx.size();
  std::vector<RiskCoveragePoint> curve;
  curve.reserve(n);
  size_t errors = 0;
  for (size_t k = 0; k < n; ++k) {
    errors += correct[idx[k]] == 0;
    curve.push_back({static_cast<double>(k + 1) / static_cast<double>(n),
                     static_cast<double>(errors) / static_cast<double>(k + 1)});
  }
  return curve;
}

double aurc(const std::vector<RiskCoveragePoint>& curve) {
  if (curve.empty()) return 0.0;
  double s = 0;
  for (const auto& pt : curve) s += pt.risk;
  return s / static_cast<double>(curve.size());
}

}  // namespace curbside::eval
