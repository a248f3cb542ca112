#include "curbside/eval/classification.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>

namespace curbside::eval {
namespace {

// Indices sorted by descending score (stable, so equal scores keep input order).
std::vector<size_t> order_descending(const std::vector<double>& score) {
  std::vector<size_t> idx(score.size());
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return score[a] > score[b]; });
  return idx;
}

double ratio(double num, double den) noexcept { return den > 0 ? num / den : 0.0; }

}  // namespace

Confusion confusion(const std::vector<int>& pred, const std::vector<int>& label) {
  assert(pred.size() == label.size());
  Confusion c;
  for (size_t i = 0; i < pred.size(); ++i) {
    const bool p = pred[i] != 0, y = label[i] != 0;
    if (p && y)
      ++c.tp;
    else if (p && !y)
      ++c.fp;
    else if (!p && y)
      ++c.fn;
    else
      ++c.tn;
  }
  return c;
}

Confusion confusion_at(const std::vector<double>& score, const std::vector<int>& label, double threshold) {
  std::vector<int> pred(score.size());
  for (size_t i = 0; i < score.size(); ++i) pred[i] = score[i] >= threshold ? 1 : 0;
  return confusion(pred, label);
}

double accuracy(const Confusion& c) noexcept {
  return ratio(static_cast<double>(c.tp + c.tn), static_cast<double>(c.n()));
}

double f1(const Confusion& c) noexcept {
  return ratio(2.0 * static_cast<double>(c.tp), static_cast<double>(2 * c.tp + c.fp + c.fn));
}

double mcc(const Confusion& c) noexcept {
  const double tp = static_cast<double>(c.tp), fp = static_cast<double>(c.fp);
  const double tn = static_cast<double>(c.tn), fn = static_cast<double>(c.fn);
  const double den = (tp + fp) * (tp + fn) * (tn + fp) * (tn + fn);
  return den > 0 ? (tp * tn - fp * fn) / std::sqrt(den) : 0.0;
}

PerClassReport per_class(const Confusion& c) noexcept {
  PerClassReport r;
  // Class 1 as positive.
  const double tp = static_cast<double>(c.tp), fp = static_cast<double>(c.fp);
  const double tn = static_cast<double>(c.tn), fn = static_cast<double>(c.fn);
  auto fill = [](ClassReport& cr, double t, double f_pos, double f_neg, int64_t support) {
    cr.precision = ratio(t, t + f_pos);
    cr.recall = ratio(t, t + f_neg);
    cr.f1 = ratio(2 * t, 2 * t + f_pos + f_neg);
    cr.support = support;
  };
  fill(r.cls[1], tp, fp, fn, c.tp + c.fn);
  // Class 0 as positive: its true positives are tn, false positives fn, false negatives fp.
  fill(r.cls[0], tn, fn, fp, c.tn + c.fp);
  return r;
}

double auc_roc(const std::vector<double>& score, const std::vector<int>& label) {
  assert(score.size() == label.size());
  const size_t n = score.size();
  std::vector<size_t> idx(n);
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return score[a] < score[b]; });
  double rank_sum_pos = 0;
  int64_t n_pos = 0;
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && score[idx[j]] == score[idx[i]]) ++j;
    const double avg_rank = 0.5 * static_cast<double>(i + 1 + j);  // ranks i+1 .. j
    for (size_t k = i; k < j; ++k) {
      if (label[idx[k]] != 0) {
        rank_sum_pos += avg_rank;
        ++n_pos;
      }
    }
    i = j;
  }
  const int64_t n_neg = static_cast<int64_t>(n) - n_pos;
  if (n_pos == 0 || n_neg == 0) return std::numeric_limits<double>::quiet_NaN();
  const double np = static_cast<double>(n_pos), nn = static_cast<double>(n_neg);
  return (rank_sum_pos - np * (np + 1) / 2) / (np * nn);
}

double within_group_auc(const std::vector<double>& score, const std::vector<int>& label,
                        const std::vector<int>& group) {
  assert(score.size() == label.size() && score.size() == group.size());
  std::vector<size_t> idx(score.size());
  std::iota(idx.begin(), idx.end(), size_t{0});
  std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return group[a] < group[b]; });
  double weighted = 0, weight = 0;
  std::vector<double> s;
  std::vector<int> y;
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    s.clear();
    y.clear();
    for (; j < idx.size() && group[idx[j]] == group[idx[i]]; ++j) {
      s.push_back(score[idx[j]]);
      y.push_back(label[idx[j]]);
    }
    const double a = auc_roc(s, y);
    if (!std::isnan(a)) {
      weighted += a * static_cast<double>(s.size());
      weight += static_cast<double>(s.size());
    }
    i = j;
  }
  return weight > 0 ? weighted / weight : std::numeric_limits<double>::quiet_NaN();
}

double average_precision(const std::vector<double>& score, const std::vector<int>& label) {
  assert(score.size() == label.size());
  const auto idx = order_descending(score);
  int64_t total_pos = 0;
  for (int y : label) total_pos += y != 0;
  if (total_pos == 0) return std::numeric_limits<double>::quiet_NaN();
  double ap = 0, prev_recall = 0;
  int64_t tp = 0, seen = 0;
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j < idx.size() && score[idx[j]] == score[idx[i]]) {
      tp += label[idx[j]] != 0;
      ++seen;
      ++j;
    }
    const double recall = static_cast<double>(tp) / static_cast<double>(total_pos);
    const double precision = static_cast<double>(tp) / static_cast<double>(seen);
    ap += (recall - prev_recall) * precision;
    prev_recall = recall;
    i = j;
  }
  return ap;
}

RocCurve roc_curve(const std::vector<double>& score, const std::vector<int>& label) {
  assert(score.size() == label.size());
  const auto idx = order_descending(score);
  int64_t total_pos = 0;
  for (int y : label) total_pos += y != 0;
  const int64_t total_neg = static_cast<int64_t>(label.size()) - total_pos;
  RocCurve r;
  r.fpr.push_back(0);
  r.tpr.push_back(0);
  r.threshold.push_back(std::numeric_limits<double>::infinity());
  int64_t tp = 0, fp = 0;
  for (size_t i = 0; i < idx.size();) {
    size_t j = i;
    while (j < idx.size() && score[idx[j]] == score[idx[i]]) {
      (label[idx[j]] != 0 ? tp : fp) += 1;
      ++j;
    }
    r.fpr.push_back(ratio(static_cast<double>(fp), static_cast<double>(total_neg)));
    r.tpr.push_back(ratio(static_cast<double>(tp), static_cast<double>(total_pos)));
    r.threshold.push_back(score[idx[i]]);
    i = j;
  }
  return r;
}

}  // namespace curbside::eval
