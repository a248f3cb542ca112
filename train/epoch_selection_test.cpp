#include "curbside/train/epoch_selection.hpp"

#include <random>

#include <gtest/gtest.h>

#include "curbside/eval/classification.hpp"
#include "curbside/eval/resampling.hpp"

namespace curbside::train {
namespace {

// Validation data of 10 videos × 40 windows; "weights" name a score vector instead of a module.
struct Fixture {
  std::vector<int> label, group;
  std::vector<std::vector<double>> scores;  // by weights index
  Fixture() {
    std::mt19937_64 rng(3);
    std::bernoulli_distribution coin(0.5);
    for (int g = 0; g < 10; ++g) {
      for (int i = 0; i < 40; ++i) {
        label.push_back(coin(rng) ? 1 : 0);
        group.push_back(g);
      }
    }
  }
  // Scores = label * signal + noise: more signal, higher AUC.
  void add(double signal, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<double> s;
    for (int y : label) s.push_back(signal * y + noise(rng));
    scores.push_back(std::move(s));
  }
  // Scores of weights `of` plus independent noise: a record that differs from it by chance.
  void perturb(size_t of, double sd, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, sd);
    std::vector<double> s = scores[of];
    for (double& v : s) v += noise(rng);
    scores.push_back(std::move(s));
  }
  double auc(size_t k) const { return eval::auc_roc(scores[k], label); }
  std::function<std::vector<double>(const EpochRecord&)> val_p() const {
    return [this](const EpochRecord& r) { return scores[std::stoul(r.weights)]; };
  }
};

TEST(EpochSelection, KeepsOnlyEpochsThatBeatEveryEarlierOne) {
  EpochSelection sel;
  int saved = 0;
  auto save = [&] { return std::to_string(saved++); };
  EXPECT_TRUE(sel.offer(5, 0.80, save));
  EXPECT_FALSE(sel.offer(10, 0.79, save));
  EXPECT_FALSE(sel.offer(15, 0.80, save));  // a tie is no improvement
  EXPECT_TRUE(sel.offer(20, 0.85, save));
  EXPECT_FALSE(sel.offer(25, 0.84, save));
  EXPECT_EQ(saved, 2);  // weights are serialised for records only
  ASSERT_EQ(sel.records().size(), 2u);
  EXPECT_EQ(sel.records()[0].epoch, 5);
  EXPECT_EQ(sel.records()[1].epoch, 20);
}

TEST(EpochSelection, ZeroToleranceKeepsTheBest) {
  Fixture f;
  f.add(0.5, 1);
  f.add(1.5, 2);
  EpochSelection sel;
  for (size_t k = 0; k < f.scores.size(); ++k)
    sel.offer(5 * static_cast<int>(k + 1), f.auc(k), [k] { return std::to_string(k); });
  bool called = false;
  const auto pick = sel.choose(0.0, f.label, f.group, [&](const EpochRecord&) {
    called = true;
    return std::vector<double>{};
  });
  EXPECT_FALSE(called);  // the plain rule needs no validation scores
  EXPECT_EQ(pick.index, 1u);
  EXPECT_TRUE(pick.candidates[1].chosen);
  EXPECT_FALSE(pick.candidates[0].chosen);
}

TEST(EpochSelection, KeepsTheEarliestRecordWithinKPairedStandardErrors) {
  Fixture f;
  f.add(0.3, 1);                        // far behind
  f.add(1.5, 2);                        // the best
  f.perturb(1, 0.05, 11);               // behind the best by chance, not by a systematic loss
  std::swap(f.scores[1], f.scores[2]);  // in epoch order: far, close, best
  ASSERT_LT(f.auc(1), f.auc(2));
  EpochSelection sel;
  for (size_t k = 0; k < f.scores.size(); ++k) {
    ASSERT_TRUE(sel.offer(5 * static_cast<int>(k + 1), f.auc(k), [k] { return std::to_string(k); })) << k;
  }
  const auto pick = sel.choose(1.0, f.label, f.group, f.val_p());
  ASSERT_EQ(pick.candidates.size(), 3u);
  // Each candidate's gap and its standard error, recomputed from the definitions.
  const auto loo_best = eval::auc_leave_one_group_out(f.scores[2], f.label, f.group);
  for (size_t k = 0; k < 2; ++k) {
    auto d = eval::auc_leave_one_group_out(f.scores[k], f.label, f.group);
    for (size_t g = 0; g < d.size(); ++g) d[g] = loo_best[g] - d[g];
    EXPECT_NEAR(pick.candidates[k].se_gap, eval::jackknife_se(d), 1e-12) << k;
    EXPECT_NEAR(pick.candidates[k].gap, f.auc(2) - f.auc(k), 1e-12) << k;
  }
  EXPECT_DOUBLE_EQ(pick.candidates[2].gap, 0.0);
  // The far record is many standard errors behind, the close one within one.
  EXPECT_GT(pick.candidates[0].gap, 3 * pick.candidates[0].se_gap);
  EXPECT_LT(pick.candidates[1].gap, pick.candidates[1].se_gap);
  EXPECT_EQ(pick.index, 1u);
  EXPECT_EQ(sel.records()[pick.index].epoch, 10);
  // A tolerance wide enough for the far record keeps it: the earliest qualifying record wins.
  const double wide = pick.candidates[0].gap / pick.candidates[0].se_gap + 0.1;
  EXPECT_EQ(sel.choose(wide, f.label, f.group, f.val_p()).index, 0u);
}

TEST(EpochSelection, CandidatesRoundTripThroughJson) {
  SelectionCandidate c{15, 0.91, 0.004, 0.003, true};
  const SelectionCandidate back = SelectionCandidate::from_json(c.to_json());
  EXPECT_EQ(back.epoch, 15);
  EXPECT_DOUBLE_EQ(back.val_auc, 0.91);
  EXPECT_DOUBLE_EQ(back.gap, 0.004);
  EXPECT_DOUBLE_EQ(back.se_gap, 0.003);
  EXPECT_TRUE(back.chosen);
}

}  // namespace
}  // namespace curbside::train
