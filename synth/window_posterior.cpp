#include "curbside/synth/window_posterior.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <set>

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace curbside::data::synth {
namespace {

constexpr int kObs = 15;

// log N(y; m, C) up to the constant 15/2 log 2pi, which is the same for every hypothesis:
// -0.5 (y-m)^T C^-1 (y-m) - 0.5 log det C. The box path's C depends on the clarity, so the
// determinant cannot be dropped.
struct GaussianTerm {
  Eigen::LLT<Eigen::MatrixXd> llt;
  double half_log_det = 0;
  void compute(const Eigen::MatrixXd& cov) {
    llt.compute(cov);
    half_log_det = llt.matrixLLT().diagonal().array().log().sum();
  }
  double log_density(const Eigen::VectorXd& r) const { return -0.5 * r.dot(llt.solve(r)) - half_log_det; }
};

double clarity_weight(const FamilyParams& p, int c) {
  double total = 0;
  for (double w : p.clarity_prior) total += w;
  return p.clarity_prior[static_cast<size_t>(c)] / total;
}

}  // namespace

double p_label_given_intent_and_clarity(const FamilyParams& p, int clarity, int z, int n) {
  const auto& q = p.vote[static_cast<size_t>(clarity)][static_cast<size_t>(z)];
  // Distribution of S = sum over annotators of 2*[cross] + 1*[not_sure]; label = 1 iff the
  // mean vote (cross 1, not_sure 0.5) >= 0.5, i.e. S >= n.
  std::vector<double> dist(static_cast<size_t>(2 * n + 1), 0.0);
  dist[0] = 1.0;
  for (int a = 0; a < n; ++a) {
    std::vector<double> next(dist.size(), 0.0);
    for (size_t s = 0; s < dist.size(); ++s) {
      if (dist[s] == 0) continue;
      if (s + 2 < next.size()) next[s + 2] += dist[s] * q[kCross];
      if (s + 1 < next.size()) next[s + 1] += dist[s] * q[kNotSure];
      next[s] += dist[s] * q[kNotCross];
    }
    dist.swap(next);
  }
  double pl = 0;
  for (int s = n; s <= 2 * n; ++s) pl += dist[static_cast<size_t>(s)];
  return pl;
}

double p_label_given_intent(const FamilyParams& p, int z, int n) {
  double total = 0;
  for (int c = 0; c < kNumClarities; ++c) total += clarity_weight(p, c) * p_label_given_intent_and_clarity(p, c, z, n);
  return total;
}

WindowTruth window_truth(const FamilyParams& p, const SyntheticVideo& v, const TargetTrack& t, int f0,
                         const EvidenceMask& mask) {
  const int f14 = f0 + kObs - 1, f15 = f0 + kObs;
  const int lo = t.phase_of(f0);
  const int jstar = t.phase_of(f15);
  auto is_key = [&](int f) { return (f - t.start_frame) % kPhaseFrames == 0; };
  auto text_phase = [&](int f) { return is_key(f) ? t.phase_of(f) : t.phase_of(f) + 1; };
  constexpr int kMaxFirst = 2;  // first_annotated is 0, 1 or 2
  // A description shown at a frame belongs to the next *annotated* key moment, which depends on
  // the (unobserved unless a key moment is in the window) first annotated phase u.
  const int hi = std::max({text_phase(f14), jstar, t.phase_of(f14) + 1, lo <= kMaxFirst - 1 ? kMaxFirst : 0});
  const int n_states = hi - lo + 1;  // <= 3 because the window spans 15 < 30 frames
  const int n_annot = static_cast<int>(v.annotators.size());

  // Observed box path and speeds, as written (rounded) in the tree.
  std::vector<int> index_of_frame;  // window position -> index into t.frames
  {
    auto it = std::lower_bound(t.frames.begin(), t.frames.end(), f0);
    for (int k = 0; k < kObs; ++k) index_of_frame.push_back(static_cast<int>(it - t.frames.begin()) + k);
  }
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(kObs, n_states);  // interpolation weights on anchors lo..hi
  Eigen::VectorXd rho(kObs), speed(kObs);
  for (int k = 0; k < kObs; ++k) {
    const int f = f0 + k;
    const int j = t.phase_of(f);
    const double w = static_cast<double>(f - t.start_frame - j * kPhaseFrames) / kPhaseFrames;
    A(k, j - lo) += 1.0 - w;
    A(k, j + 1 - lo) += w;
    const auto& b = t.boxes[static_cast<size_t>(index_of_frame[static_cast<size_t>(k)])];
    const double cx = 0.5 * (b[0] + b[2]), h = b[3] - b[1];
    rho(k) = t.side * (cx - kMidline) / h;
    speed(k) = v.speed_kmh[static_cast<size_t>(f)];
  }
  std::array<GaussianTerm, kNumClarities> kin;  // the box path's jitter depends on the clarity
  GaussianTerm spd;
  const Eigen::MatrixXd AAt = A * A.transpose();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(kObs, kObs);
  for (int c = 0; c < kNumClarities; ++c) {
    const double sd = p.frame_sd[static_cast<size_t>(c)];
    kin[static_cast<size_t>(c)].compute(p.anchor_sd * p.anchor_sd * AAt + sd * sd * I);
  }
  // A bystander's intent moves neither the ego speed nor the decisions, and the ego-relevant
  // intent that does is independent of it: both factor out of its posterior.
  const bool use_speed = mask.speed && !v.speed_missing && t.ego_reacts;
  const bool use_decisions = mask.decisions && t.ego_reacts;
  spd.compute(p.speed_base_sd * p.speed_base_sd * Eigen::MatrixXd::Ones(kObs, kObs) +
              p.speed_anchor_sd * p.speed_anchor_sd * AAt + p.speed_frame_sd * p.speed_frame_sd * I);

  std::set<int> decision_phases;
  std::vector<int> window_keys;  // phases of the key moments inside the window
  for (int f = f0; f <= f14; ++f) {
    decision_phases.insert(t.phase_of(f));
    if (is_key(f)) window_keys.push_back(t.phase_of(f));
  }
  const double pi = mask.scene_prior
                        ? p.stationary_intent(v.n_other_vehicles, v.n_other_pedestrians)
                        : p.stationary_intent(p.n_vehicles_min + (p.n_vehicles_max - p.n_vehicles_min) / 2,
                                              p.n_pedestrians_min + (p.n_pedestrians_max - p.n_pedestrians_min) / 2);
  const double p01 = p.switch_rate * pi, p10 = p.switch_rate * (1 - pi);

  // Hypotheses: (clarity, u, latent combination over phases lo..hi).
  const int n_combo = 1 << n_states;
  const int n_hyp_per_clarity = (kMaxFirst + 1) * n_combo;
  std::vector<double> logw(static_cast<size_t>(kNumClarities * n_hyp_per_clarity), -INFINITY);
  for (int h = 0; h < kNumClarities * n_hyp_per_clarity; ++h) {
    const int clarity = h / n_hyp_per_clarity;
    const int u = (h % n_hyp_per_clarity) / n_combo, combo = h % n_combo;
    const double pu = p.first_annotated_prior[static_cast<size_t>(u)];
    const double pc = clarity_weight(p, clarity);
    if (pu <= 0 || pc <= 0) continue;
    // The key_frame flags of key moments in the window reveal whether they were annotated.
    bool consistent = true;
    for (int j : window_keys) consistent = consistent && ((j >= u) == (j >= t.first_annotated));
    if (!consistent) continue;
    std::set<int> text_phases;
    for (int f = f0; f <= f14; ++f) text_phases.insert(std::max(u, text_phase(f)));
    auto z = [&](int j) { return (combo >> (j - lo)) & 1; };
    double lw = std::log(pc) + std::log(pu) + std::log(z(lo) ? pi : 1 - pi);
    for (int j = lo + 1; j <= hi; ++j) {
      const int a = z(j - 1), b = z(j);
      const double tr = a == 0 ? (b ? p01 : 1 - p01) : (b ? 1 - p10 : p10);
      lw += std::log(tr);
    }
    Eigen::VectorXd mu_anchor(n_states), off_anchor(n_states);
    for (int j = lo; j <= hi; ++j) {
      mu_anchor(j - lo) = p.anchor_mean[static_cast<size_t>(z(j))];
      off_anchor(j - lo) = p.speed_offset[static_cast<size_t>(z(j))];
    }
    if (mask.kinematics) lw += kin[static_cast<size_t>(clarity)].log_density(rho - A * mu_anchor);
    if (use_speed) lw += spd.log_density(speed - (Eigen::VectorXd::Constant(kObs, p.speed_base_mean) + A * off_anchor));
    if (use_decisions) {
      for (int j : decision_phases) {
        const int g = t.start_frame / kPhaseFrames + j;
        for (size_t d = 0; d < v.drivers.size(); ++d) {
          lw += std::log(p.decision[static_cast<size_t>(z(j))][v.decision_speed[d][static_cast<size_t>(g)]]);
        }
      }
    }
    if (mask.text) {
      for (int j : text_phases) {
        for (const auto& desc : t.desc[static_cast<size_t>(j)]) {
          for (int c = 0; c < kNumCues; ++c) {
            lw += std::log(p.cue[static_cast<size_t>(c)][static_cast<size_t>(z(j))][desc.cues[static_cast<size_t>(c)]]);
          }
        }
      }
    }
    logw[static_cast<size_t>(h)] = lw;
  }
  const double mx = *std::max_element(logw.begin(), logw.end());
  double total = 0, latent = 0;
  std::vector<double> post(logw.size());
  for (size_t c = 0; c < logw.size(); ++c) {
    post[c] = std::exp(logw[c] - mx);
    total += post[c];
  }
  std::array<std::array<double, 2>, kNumClarities> pl{};  // P(label = 1 | clarity, z)
  for (int c = 0; c < kNumClarities; ++c)
    for (int zs : {0, 1})
      pl[static_cast<size_t>(c)][static_cast<size_t>(zs)] = p_label_given_intent_and_clarity(p, c, zs, n_annot);
  WindowTruth out;
  double plabel = 0;
  for (size_t h = 0; h < post.size(); ++h) {
    const int clarity = static_cast<int>(h) / n_hyp_per_clarity;
    const int u = (static_cast<int>(h) % n_hyp_per_clarity) / n_combo, combo = static_cast<int>(h) % n_combo;
    const int zs = (combo >> (jstar - lo)) & 1;
    latent += zs * post[h];
    out.p_clarity[static_cast<size_t>(clarity)] += post[h] / total;
    // Before the first annotation everyone is not_sure: mean 0.5, label 1.
    plabel += post[h] * (jstar < u ? 1.0 : pl[static_cast<size_t>(clarity)][static_cast<size_t>(zs)]);
  }
  out.p_latent = latent / total;
  out.p_label = plabel / total;
  out.z = t.z[static_cast<size_t>(jstar)];
  out.clarity = t.clarity;
  out.soft_label = t.soft_label_at(f15);
  out.label = out.soft_label >= 0.5 ? 1 : 0;
  return out;
}

}  // namespace curbside::data::synth
