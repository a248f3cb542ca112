#include "curbside/baselines/video_bootstrap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>

#include "curbside/eval/classification.hpp"
#include "curbside/eval/selective.hpp"

namespace curbside::baselines {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

std::vector<int> densify(const std::vector<int>& ids, int& count) {
  std::map<int, int> id;
  std::vector<int> out;
  out.reserve(ids.size());
  for (int v : ids) out.push_back(id.emplace(v, static_cast<int>(id.size())).first->second);
  count = static_cast<int>(id.size());
  return out;
}

// weighted_auc over windows already sorted by ascending score (`order`).
double weighted_auc_sorted(const std::vector<double>& score, const std::vector<int>& label,
                           const std::vector<double>& weight, const std::vector<size_t>& order) {
  double below = 0, pairs = 0, pos = 0, neg = 0;
  for (size_t b = 0; b < order.size();) {
    size_t e = b;
    double wp = 0, wn = 0;
    while (e < order.size() && score[order[e]] == score[order[b]]) {
      (label[order[e]] ? wp : wn) += weight[order[e]];
      ++e;
    }
    pairs += wp * (below + 0.5 * wn);
    below += wn;
    pos += wp;
    neg += wn;
    b = e;
  }
  return pos > 0 && neg > 0 ? pairs / (pos * neg) : kNaN;
}

std::vector<size_t> ascending(const std::vector<double>& score) {
  std::vector<size_t> order(score.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return score[a] < score[b]; });
  return order;
}

// The segments that hold both classes: their own AUC, window count and video.
struct Segments {
  std::vector<double> auc, n;
  std::vector<int> video;
};

Segments segment_aucs(const std::vector<double>& score, const std::vector<int>& label, const std::vector<int>& video,
                      const std::vector<int>& segment, int n_segments) {
  std::vector<std::vector<size_t>> rows(static_cast<size_t>(n_segments));
  for (size_t i = 0; i < segment.size(); ++i) rows[static_cast<size_t>(segment[i])].push_back(i);
  Segments s;
  for (const auto& r : rows) {
    std::vector<double> sc;
    std::vector<int> y;
    for (size_t i : r) {
      sc.push_back(score[i]);
      y.push_back(label[i]);
    }
    const double a = eval::auc_roc(sc, y);
    if (!std::isfinite(a)) continue;
    s.auc.push_back(a);
    s.n.push_back(static_cast<double>(r.size()));
    s.video.push_back(video[r.front()]);
  }
  return s;
}

// Window-weighted mean of the segments' AUCs, each segment's weight times its video's count.
double within_segment(const Segments& s, const std::vector<double>& video_weight) {
  double num_sum = 0, den = 0;
  for (size_t k = 0; k < s.auc.size(); ++k) {
    const double w = s.n[k] * video_weight[static_cast<size_t>(s.video[k])];
    num_sum += w * s.auc[k];
    den += w;
  }
  return den > 0 ? num_sum / den : kNaN;
}

void set_interval(Estimate& e, std::vector<double> replicates, double level) {
  replicates.erase(std::remove_if(replicates.begin(), replicates.end(), [](double v) { return !std::isfinite(v); }),
                   replicates.end());
  if (replicates.empty()) return;
  e.lo = eval::quantile(replicates, (1 - level) / 2);
  e.hi = eval::quantile(replicates, 1 - (1 - level) / 2);
}

}  // namespace

nlohmann::json Estimate::to_json() const { return {{"value", num(value)}, {"lo", num(lo)}, {"hi", num(hi)}}; }

nlohmann::json AucEstimates::to_json() const {
  return {{"n", n},
          {"videos", videos},
          {"segments", segments},
          {"auc", pooled.to_json()},
          {"auc_within_segment", within_segment.to_json()}};
}

double weighted_auc(const std::vector<double>& score, const std::vector<int>& label,
                    const std::vector<double>& weight) {
  return weighted_auc_sorted(score, label, weight, ascending(score));
}

AucEstimates bootstrap_auc(const std::vector<double>& score, const std::vector<int>& label,
                           const std::vector<int>& video_in, const std::vector<int>& segment_in,
                           const BootstrapOptions& options) {
  AucEstimates out{{kNaN, kNaN, kNaN}, {kNaN, kNaN, kNaN}, static_cast<int64_t>(score.size()), 0, 0};
  const std::vector<int> video = densify(video_in, out.videos);
  const std::vector<int> segment = densify(segment_in, out.segments);
  out.pooled.value = eval::auc_roc(score, label);
  out.within_segment.value = eval::within_group_auc(score, label, segment);
  if (options.replicates <= 0 || out.videos == 0) return out;
  const std::vector<size_t> order = ascending(score);
  const Segments segs = segment_aucs(score, label, video, segment, out.segments);
  std::mt19937_64 engine(options.seed);
  std::vector<double> pooled, within, video_weight(static_cast<size_t>(out.videos)), weight(score.size());
  for (int b = 0; b < options.replicates; ++b) {
    std::fill(video_weight.begin(), video_weight.end(), 0.0);
    for (int k = 0; k < out.videos; ++k) video_weight[engine() % static_cast<uint64_t>(out.videos)] += 1.0;
    for (size_t i = 0; i < score.size(); ++i) weight[i] = video_weight[static_cast<size_t>(video[i])];
    pooled.push_back(weighted_auc_sorted(score, label, weight, order));
    within.push_back(within_segment(segs, video_weight));
  }
  set_interval(out.pooled, std::move(pooled), options.level);
  set_interval(out.within_segment, std::move(within), options.level);
  return out;
}

}  // namespace curbside::baselines
