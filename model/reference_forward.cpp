#include "curbside/model/reference_forward.hpp"

#include <algorithm>
#include <cmath>

namespace curbside {
namespace {

using Vec = std::vector<double>;

struct Ref {
  const TensorMap& t;
  const std::vector<float>& w(const std::string& n) const { return t.at(n).data; }
  int rows(const std::string& n) const { return static_cast<int>(t.at(n).shape[0]); }

  // Linear(n→m): y = W x + b, W [m, n] row-major (PyTorch).
  Vec linear(const std::string& weight, const std::string& bias, const Vec& x) const {
    const auto& W = w(weight);
    const int m = rows(weight);
    const int n = static_cast<int>(x.size());
    Vec y(m, 0.0);
    for (int i = 0; i < m; ++i) {
      double s = bias.empty() ? 0.0 : static_cast<double>(w(bias)[i]);
      for (int j = 0; j < n; ++j) s += static_cast<double>(W[static_cast<size_t>(i) * n + j]) * x[j];
      y[i] = s;
    }
    return y;
  }
  Vec linear(const std::string& prefix, const Vec& x) const { return linear(prefix + ".weight", prefix + ".bias", x); }

  Vec layer_norm(const std::string& prefix, const Vec& x) const {
    const int n = static_cast<int>(x.size());
    double mean = 0;
    for (double v : x) mean += v;
    mean /= n;
    double var = 0;
    for (double v : x) var += (v - mean) * (v - mean);
    var /= n;
    Vec y(n);
    for (int i = 0; i < n; ++i) {
      y[i] = (x[i] - mean) / std::sqrt(var + 1e-5) * w(prefix + ".weight")[i] + w(prefix + ".bias")[i];
    }
    return y;
  }
};

double gelu(double x) { return 0.5 * x * (1.0 + std::erf(x / std::sqrt(2.0))); }
Vec gelu(Vec x) {
  for (double& v : x) v = gelu(v);
  return x;
}
double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

// The percentile of x in a quantile table, the plain way: a linear scan for the last knot at or
// below x, then linear interpolation to the next (0 below the first knot, 1 from the last on).
double table_percentile(const std::vector<float>& knots, double x) {
  const std::size_t n = knots.size();
  if (n < 2 || std::isnan(x)) return std::nan("");
  if (x < knots[0]) return 0.0;
  if (x >= knots[n - 1]) return 1.0;
  std::size_t k = 0;
  while (k + 1 < n && knots[k + 1] <= x) ++k;
  return (static_cast<double>(k) + (x - knots[k]) / (static_cast<double>(knots[k + 1]) - knots[k])) /
         static_cast<double>(n - 1);
}

// PyTorch MultiheadAttention over 4 tokens: returns per-token outputs and head-averaged weights.
std::vector<Vec> mha(const Ref& r, const std::string& p, const std::vector<Vec>& x, int heads, double A[4][4]) {
  const int d = static_cast<int>(x[0].size());
  const int dk = d / heads;
  std::vector<Vec> q(4), k(4), v(4);
  for (int t = 0; t < 4; ++t) {
    Vec all = r.linear(p + "in_proj_weight", p + "in_proj_bias", x[t]);  // rows q, k, v
    q[t] = Vec(all.begin(), all.begin() + d);
    k[t] = Vec(all.begin() + d, all.begin() + 2 * d);
    v[t] = Vec(all.begin() + 2 * d, all.end());
  }
  std::vector<Vec> cat(4, Vec(d, 0.0));
  if (A) {
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) A[i][j] = 0;
  }
  for (int h = 0; h < heads; ++h) {
    for (int t = 0; t < 4; ++t) {
      double s[4];
      for (int u = 0; u < 4; ++u) {
        double dot = 0;
        for (int c = 0; c < dk; ++c) dot += q[t][h * dk + c] * k[u][h * dk + c];
        s[u] = dot / std::sqrt(static_cast<double>(dk));
      }
      const double mx = *std::max_element(s, s + 4);
      double sum = 0;
      for (double& e : s) {
        e = std::exp(e - mx);
        sum += e;
      }
      for (double& e : s) e /= sum;
      for (int c = 0; c < dk; ++c) {
        double o = 0;
        for (int u = 0; u < 4; ++u) o += s[u] * v[u][h * dk + c];
        cat[t][h * dk + c] = o;
      }
      if (A) {
        for (int u = 0; u < 4; ++u) A[t][u] += s[u] / heads;
      }
    }
  }
  std::vector<Vec> out(4);
  for (int t = 0; t < 4; ++t) out[t] = r.linear(p + "out_proj.weight", p + "out_proj.bias", cat[t]);
  return out;
}

double mahalanobis(const Vec& mu, const std::vector<float>& mean, size_t mean_offset, const std::vector<float>& P) {
  const size_t n = mu.size();
  double s = 0;
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      s += (mu[i] - mean[mean_offset + i]) * static_cast<double>(P[i * n + j]) * (mu[j] - mean[mean_offset + j]);
    }
  }
  return s;
}

}  // namespace

Result<ReferenceOutput> reference_forward(const Bundle& bundle, const std::vector<float>& attention,
                                          const std::vector<float>& positional, const std::vector<float>& situational) {
  const ModelDims& dims = bundle.config.dims;
  const Ref r{bundle.tensors};
  const std::vector<float>* raw[3] = {&attention, &positional, &situational};
  for (int s = 0; s < 3; ++s) {
    const char* name = to_string(static_cast<Stream>(s));
    if (static_cast<int>(raw[s]->size()) != dims.in[s]) {
      return invalid_argument(std::string(name) + " has " + std::to_string(raw[s]->size()) + " values, expected " +
                              std::to_string(dims.in[s]));
    }
    for (size_t i = 0; i < raw[s]->size(); ++i) {
      if (!std::isfinite((*raw[s])[i]))
        return invalid_argument(std::string(name) + "[" + std::to_string(i) + "] is not finite");
    }
  }
  // §1: interactions on raw values (float product, as the raw values are float), then scaling.
  std::vector<Vec> streams(4);
  for (int s = 0; s < 3; ++s) streams[s] = Vec(raw[s]->begin(), raw[s]->end());
  for (const FeaturePair& p : bundle.schema.pairs()) {
    const float prod =
        (*raw[static_cast<int>(p.u_stream)])[p.u_index] * (*raw[static_cast<int>(p.v_stream)])[p.v_index];
    if (!std::isfinite(prod))
      return invalid_argument("interaction[" + std::to_string(streams[3].size()) + "] is not finite");
    streams[3].push_back(prod);
  }
  const char* sn[4] = {"att", "pos", "sit", "int"};
  for (int s = 0; s < 4; ++s) {
    const auto& med = r.w(std::string("scaler.") + sn[s] + ".median");
    const auto& iqr = r.w(std::string("scaler.") + sn[s] + ".iqr");
    for (size_t i = 0; i < streams[s].size(); ++i) {
      const double q = iqr[i] == 0.0f ? 1.0 : iqr[i];
      streams[s][i] = (streams[s][i] - med[i]) / q;
    }
  }
  // §2 highway encoders.
  const int d = dims.d;
  std::vector<Vec> X(4);
  for (int s = 0; s < 4; ++s) {
    const std::string p = std::string("enc.") + sn[s] + ".";
    const Vec T = r.linear(p + "t2", gelu(r.layer_norm(p + "ln", r.linear(p + "t1", streams[s]))));
    const Vec P = r.linear(p + "p", streams[s]);
    const Vec G = r.linear(p + "g", streams[s]);
    X[s].resize(d);
    for (int c = 0; c < d; ++c) {
      const double g = sigmoid(G[c]);
      X[s][c] = g * T[c] + (1 - g) * P[c] + r.w("stream_emb")[static_cast<size_t>(s) * d + c];
    }
  }
  // §3 pre-norm layers.
  for (int l = 0; l < dims.layers; ++l) {
    const std::string p = "layers." + std::to_string(l) + ".";
    std::vector<Vec> n1(4);
    for (int t = 0; t < 4; ++t) n1[t] = r.layer_norm(p + "ln1", X[t]);
    const auto att = mha(r, p + "attn.", n1, dims.heads, nullptr);
    for (int t = 0; t < 4; ++t)
      for (int c = 0; c < d; ++c) X[t][c] += att[t][c];
    for (int t = 0; t < 4; ++t) {
      const Vec f = r.linear(p + "ff2", gelu(r.linear(p + "ff1", r.layer_norm(p + "ln2", X[t]))));
      for (int c = 0; c < d; ++c) X[t][c] += f[c];
    }
  }
  // §4 cross-stream attention, z = flatten(Z) token-major.
  ReferenceOutput out;
  const auto Z = mha(r, "xattn.", X, dims.heads, out.attention);
  Vec z;
  for (int t = 0; t < 4; ++t) z.insert(z.end(), Z[t].begin(), Z[t].end());
  // §5 head.
  Vec h = gelu(r.layer_norm("head.ln0", r.linear("head.l0", z)));
  for (int k = 1; k <= 3; ++k) {
    const std::string i = std::to_string(k);
    const Vec a = gelu(r.layer_norm("head.ln" + i, r.linear("head.r" + i, h)));
    const Vec b = r.linear("head.q" + i + ".weight", "", h);
    h = a;
    for (size_t c = 0; c < h.size(); ++c) h[c] += b[c];
  }
  const Vec zc = gelu(r.linear("head.c1", h));
  out.logit = r.linear("head.c2", zc)[0];
  const Calibration& cal = bundle.config.calibration;
  out.p_raw = sigmoid(out.logit);
  out.p_cal = sigmoid(out.logit / cal.tau);
  out.crossing = out.p_cal >= cal.threshold;
  out.confidence = std::max(out.p_cal, 1 - out.p_cal);
  // §6 uncertainty.
  out.mu = r.linear("vae.mu", z);
  const Vec lv = r.linear("vae.lv", z);
  double s = 0;
  for (size_t i = 0; i < lv.size(); ++i) s += 1 + lv[i] - out.mu[i] * out.mu[i] - std::exp(lv[i]);
  out.kl = -0.5 * s;
  out.kl_score = sigmoid(out.kl);
  out.d2 = mahalanobis(out.mu, r.w("maha.mean"), 0, r.w("maha.precision"));
  const double c0 = mahalanobis(out.mu, r.w("maha.class_means"), 0, r.w("maha.class_precision"));
  const double c1 = mahalanobis(out.mu, r.w("maha.class_means"), out.mu.size(), r.w("maha.class_precision"));
  out.d2_cc = std::min(c0, c1);
  // Percentiles and abstain reasons (docs/model.md, "Uncertainty"), in double.
  const UncertaintyReference& u = bundle.config.uncertainty;
  out.kl_percentile = table_percentile(u.kl.knots, out.kl);
  out.d2_percentile = table_percentile(u.d2.knots, out.d2);
  out.d2_cc_percentile = table_percentile(u.d2_cc.knots, out.d2_cc);
  if (out.d2_cc > cal.abstain_threshold) {
    out.reason = AbstainReason::out_of_distribution;
  } else if (std::fabs(out.p_cal - cal.threshold) < u.ambiguity_margin) {
    out.reason = AbstainReason::ambiguous;
  }
  out.abstain = out.reason != AbstainReason::none;
  return out;
}

}  // namespace curbside
