#include "curbside/eval/classification.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace curbside::eval {
namespace {

// Reference AUC: fraction of (positive, negative) pairs ranked correctly, ties count 1/2.
double auc_by_pairs(const std::vector<double>& s, const std::vector<int>& y) {
  double num = 0, den = 0;
  for (size_t i = 0; i < s.size(); ++i) {
    for (size_t j = 0; j < s.size(); ++j) {
      if (y[i] == 1 && y[j] == 0) {
        den += 1;
        num += s[i] > s[j] ? 1.0 : (s[i] == s[j] ? 0.5 : 0.0);
      }
    }
  }
  return num / den;
}

// Reference AP: for each distinct threshold t (descending), count precision and recall of
// "score >= t" directly, and sum (R_k - R_{k-1}) P_k.
double ap_by_counting(const std::vector<double>& s, const std::vector<int>& y) {
  std::vector<double> t = s;
  std::sort(t.begin(), t.end(), std::greater<double>());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  double total_pos = 0;
  for (int v : y) total_pos += v;
  double ap = 0, prev_r = 0;
  for (double th : t) {
    double tp = 0, pp = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      if (s[i] >= th) {
        pp += 1;
        tp += y[i];
      }
    }
    const double r = tp / total_pos;
    ap += (r - prev_r) * (tp / pp);
    prev_r = r;
  }
  return ap;
}

TEST(Classification, ConfusionDerivedMetricsMatchHandValues) {
  Confusion c;
  c.tp = 3;
  c.fp = 1;
  c.tn = 4;
  c.fn = 2;
  EXPECT_DOUBLE_EQ(accuracy(c), 0.7);
  EXPECT_DOUBLE_EQ(f1(c), 6.0 / 9.0);
  EXPECT_NEAR(mcc(c), 10.0 / std::sqrt(600.0), 1e-15);
  const PerClassReport r = per_class(c);
  EXPECT_DOUBLE_EQ(r.cls[1].precision, 0.75);
  EXPECT_DOUBLE_EQ(r.cls[1].recall, 0.6);
  EXPECT_DOUBLE_EQ(r.cls[0].precision, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(r.cls[0].recall, 0.8);
  EXPECT_DOUBLE_EQ(r.cls[0].f1, 8.0 / 11.0);
  EXPECT_EQ(r.cls[0].support, 5);
  EXPECT_EQ(r.cls[1].support, 5);
}

TEST(Classification, DegenerateConfusionGivesZeroNotNan) {
  Confusion c;
  c.tn = 5;  // no positives at all
  EXPECT_EQ(f1(c), 0.0);
  EXPECT_EQ(mcc(c), 0.0);
}

TEST(Classification, ConfusionAtThresholdUsesGreaterOrEqual) {
  const Confusion c = confusion_at({0.2, 0.5, 0.7}, {0, 1, 0}, 0.5);
  EXPECT_EQ(c.tp, 1);
  EXPECT_EQ(c.fp, 1);
  EXPECT_EQ(c.tn, 1);
  EXPECT_EQ(c.fn, 0);
}

TEST(Classification, AucAndApMatchScikitLearnDocExample) {
  // sklearn docs: roc_auc_score = 0.75, average_precision_score = 0.8333...
  const std::vector<double> s = {0.1, 0.4, 0.35, 0.8};
  const std::vector<int> y = {0, 0, 1, 1};
  EXPECT_DOUBLE_EQ(auc_roc(s, y), 0.75);
  EXPECT_NEAR(average_precision(s, y), 0.5 * 1.0 + 0.5 * (2.0 / 3.0), 1e-15);
}

TEST(Classification, TiedScoresCountHalfInAucAndGroupInAp) {
  // Pairs (pos, neg): (0.5,0.5)=1/2, (0.5,0.2)=1, (0.9,0.5)=1, (0.9,0.2)=1 -> 3.5/4.
  EXPECT_DOUBLE_EQ(auc_roc({0.5, 0.5, 0.2, 0.9}, {1, 0, 0, 1}), 0.875);
  // Thresholds 0.9: P=1, R=1/2; 0.5 (two samples, one positive): P=2/3, R=1.
  EXPECT_NEAR(average_precision({0.9, 0.5, 0.5, 0.2}, {1, 1, 0, 0}), 0.5 + 0.5 * 2.0 / 3.0, 1e-15);
}

TEST(Classification, AucAndApMatchBruteForceOnRandomTiedData) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 9);  // few distinct values -> many ties
  std::bernoulli_distribution coin(0.4);
  std::vector<double> s(300);
  std::vector<int> y(300);
  for (size_t i = 0; i < s.size(); ++i) {
    y[i] = coin(rng) ? 1 : 0;
    s[i] = level(rng) / 10.0 + 0.15 * y[i];
  }
  EXPECT_NEAR(auc_roc(s, y), auc_by_pairs(s, y), 1e-12);
  EXPECT_NEAR(average_precision(s, y), ap_by_counting(s, y), 1e-12);
}

TEST(Classification, AucIsNanWithOneClass) {
  EXPECT_TRUE(std::isnan(auc_roc({0.1, 0.2}, {1, 1})));
  EXPECT_TRUE(std::isnan(average_precision({0.1, 0.2}, {0, 0})));
}

TEST(Classification, WithinGroupAucWeighsGroupsBySizeAndSkipsOneClassGroups) {
  // Group 7: 4 samples, AUC 0.75 (as above); group 2: 2 samples, AUC 0; group 5: one class only.
  const std::vector<double> s = {0.1, 0.4, 0.35, 0.8, 0.9, 0.2, 0.3, 0.6};
  const std::vector<int> y = {0, 0, 1, 1, 0, 1, 1, 1};
  const std::vector<int> g = {7, 7, 7, 7, 2, 2, 5, 5};
  EXPECT_NEAR(within_group_auc(s, y, g), (4 * 0.75 + 2 * 0.0) / 6, 1e-15);
  // The pooled AUC of the same scores differs: it also ranks across groups.
  EXPECT_GT(std::abs(auc_roc(s, y) - within_group_auc(s, y, g)), 0.01);
  EXPECT_TRUE(std::isnan(within_group_auc({0.1, 0.2}, {1, 1}, {0, 0})));
}

TEST(Classification, RocCurveTrapezoidAreaEqualsAuc) {
  const std::vector<double> s = {0.5, 0.5, 0.2, 0.9, 0.3, 0.3, 0.7};
  const std::vector<int> y = {1, 0, 0, 1, 1, 0, 0};
  const RocCurve r = roc_curve(s, y);
  ASSERT_EQ(r.fpr.size(), 6u);  // origin + 5 distinct scores
  EXPECT_DOUBLE_EQ(r.fpr.back(), 1.0);
  EXPECT_DOUBLE_EQ(r.tpr.back(), 1.0);
  double area = 0;
  for (size_t i = 1; i < r.fpr.size(); ++i) {
    area += (r.fpr[i] - r.fpr[i - 1]) * 0.5 * (r.tpr[i] + r.tpr[i - 1]);
  }
  EXPECT_NEAR(area, auc_by_pairs(s, y), 1e-12);
}

}  // namespace
}  // namespace curbside::eval
