#include "curbside/eval/calibration.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace curbside::eval {
namespace {

std::vector<ReliabilityBin> bin_values(const std::vector<double>& value, const std::vector<double>& outcome,
                                       int n_bins) {
  std::vector<ReliabilityBin> bins(static_cast<size_t>(n_bins));
  for (int b = 0; b < n_bins; ++b) {
    bins[b].lo = static_cast<double>(b) / n_bins;
    bins[b].hi = static_cast<double>(b + 1) / n_bins;
  }
  for (size_t i = 0; i < value.size(); ++i) {
    // Bin b holds (b/n, (b+1)/n]; 0 goes to bin 0.
    int b = static_cast<int>(std::ceil(value[i] * n_bins)) - 1;
    b = std::clamp(b, 0, n_bins - 1);
    bins[b].count += 1;
    bins[b].mean_confidence += value[i];
    bins[b].mean_outcome += outcome[i];
  }
  for (auto& bin : bins) {
    if (bin.count > 0) {
      bin.mean_confidence /= static_cast<double>(bin.count);
      bin.mean_outcome /= static_cast<double>(bin.count);
    }
  }
  return bins;
}

// log(1 + exp(x)) without overflow.
double softplus(double x) { return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x)); }

}  // namespace

double brier(const std::vector<double>& p, const std::vector<int>& label) {
  assert(p.size() == label.size());
  double s = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const double d = p[i] - (label[i] != 0 ? 1.0 : 0.0);
    s += d * d;
  }
  return p.empty() ? 0.0 : s / static_cast<double>(p.size());
}

std::vector<ReliabilityBin> reliability_class1(const std::vector<double>& p, const std::vector<int>& label,
                                               int n_bins) {
  assert(p.size() == label.size());
  std::vector<double> y(label.size());
  for (size_t i = 0; i < label.size(); ++i) y[i] = label[i] != 0 ? 1.0 : 0.0;
  return bin_values(p, y, n_bins);
}

std::vector<ReliabilityBin> reliability_confidence(const std::vector<double>& p, const std::vector<int>& label,
                                                   int n_bins) {
  assert(p.size() == label.size());
  std::vector<double> conf(p.size()), correct(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    conf[i] = std::max(p[i], 1.0 - p[i]);
    const int pred = p[i] >= 0.5 ? 1 : 0;
    correct[i] = pred == (label[i] != 0 ? 1 : 0) ? 1.0 : 0.0;
  }
  return bin_values(conf, correct, n_bins);
}

double ece(const std::vector<ReliabilityBin>& bins) {
  long n = 0;
  for (const auto& b : bins) n += b.count;
  if (n == 0) return 0.0;
  double e = 0;
  for (const auto& b : bins) {
    e += static_cast<double>(b.count) / static_cast<double>(n) * std::abs(b.mean_outcome - b.mean_confidence);
  }
  return e;
}

double ece_class1(const std::vector<double>& p, const std::vector<int>& label) {
  return ece(reliability_class1(p, label));
}

double ece_confidence(const std::vector<double>& p, const std::vector<int>& label) {
  return ece(reliability_confidence(p, label));
}

double nll(const std::vector<double>& p, const std::vector<int>& label) {
  assert(p.size() == label.size());
  constexpr double kEps = 1e-15;
  double s = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    const double q = std::clamp(p[i], kEps, 1.0 - kEps);
    s -= label[i] != 0 ? std::log(q) : std::log1p(-q);
  }
  return p.empty() ? 0.0 : s / static_cast<double>(p.size());
}

double nll_logits(const std::vector<double>& logit, const std::vector<int>& label, double tau) {
  assert(logit.size() == label.size());
  double s = 0;
  for (size_t i = 0; i < logit.size(); ++i) {
    const double z = logit[i] / tau;
    // -[y log sigmoid(z) + (1-y) log(1 - sigmoid(z))] = softplus(z) - y z
    s += softplus(z) - (label[i] != 0 ? z : 0.0);
  }
  return logit.empty() ? 0.0 : s / static_cast<double>(logit.size());
}

double fit_temperature(const std::vector<double>& logit, const std::vector<int>& label, double tau_min,
                       double tau_max) {
  const double inv_phi = (std::sqrt(5.0) - 1) / 2;
  double a = std::log(tau_min), b = std::log(tau_max);
  double c = b - inv_phi * (b - a), d = a + inv_phi * (b - a);
  double fc = nll_logits(logit, label, std::exp(c)), fd = nll_logits(logit, label, std::exp(d));
  while (b - a > 1e-9) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - inv_phi * (b - a);
      fc = nll_logits(logit, label, std::exp(c));
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + inv_phi * (b - a);
      fd = nll_logits(logit, label, std::exp(d));
    }
  }
  return std::exp(0.5 * (a + b));
}

BiasTemperature fit_bias_temperature(const std::vector<double>& logit, const std::vector<int>& label, double tau_min,
                                     double tau_max) {
  assert(logit.size() == label.size());
  // p = sigmoid(a * logit + c): a = 1 / tau, c = bias / tau. Start from tau alone.
  const double tau0 = fit_temperature(logit, label, tau_min, tau_max);
  double a = 1.0 / tau0, c = 0.0;
  auto nll_at = [&](double aa, double cc) {
    double s = 0;
    for (size_t i = 0; i < logit.size(); ++i) {
      const double z = aa * logit[i] + cc;
      s += softplus(z) - (label[i] != 0 ? z : 0.0);
    }
    return s;
  };
  double f = nll_at(a, c);
  for (int it = 0; it < 100 && !logit.empty(); ++it) {
    double ga = 0, gc = 0, haa = 0, hac = 0, hcc = 0;
    for (size_t i = 0; i < logit.size(); ++i) {
      const double x = logit[i], z = a * x + c;
      const double p = 1.0 / (1.0 + std::exp(-z)), r = p - (label[i] != 0 ? 1.0 : 0.0), w = p * (1 - p);
      ga += r * x;
      gc += r;
      haa += w * x * x;
      hac += w * x;
      hcc += w;
    }
    const double det = haa * hcc - hac * hac;
    if (!(det > 0)) break;
    const double da = (hcc * ga - hac * gc) / det, dc = (haa * gc - hac * ga) / det;
    double step = 1.0, fn = f;
    for (int h = 0; h < 30; ++h, step /= 2) {
      fn = nll_at(a - step * da, c - step * dc);
      if (fn <= f) break;
    }
    if (fn > f) break;
    a -= step * da;
    c -= step * dc;
    const bool done = f - fn <= 1e-12 * std::max(1.0, f);
    f = fn;
    if (done) break;
  }
  BiasTemperature r;
  r.tau = std::clamp(1.0 / a, tau_min, tau_max);
  if (!(a > 0)) r.tau = tau_max;  // logits anti-correlated with labels: flatten them
  r.bias = a > 0 ? c / a : 0.0;
  return r;
}

}  // namespace curbside::eval
