// Hot-path rule, tested: Model::infer performs no heap allocation, for every batch size.
// Two independent guards:
//  1. Eigen's EIGEN_RUNTIME_NO_MALLOC: this binary links a copy of the engine compiled with it
//     and with assertions on (curbside_model_checked); set_is_malloc_allowed(false) makes any
//     Eigen allocation abort.
//  2. An allocation counter (tests/support/malloc_counter.hpp): every allocator entry point is
//     replaced in this binary and counted on the test thread while a Guard lives.
#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>

#include <gtest/gtest.h>

#include "curbside/model/engine_test_util.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/random_bundle.hpp"
#include "tests/support/malloc_counter.hpp"

#ifndef EIGEN_RUNTIME_NO_MALLOC
#error "no_malloc_test must be compiled with EIGEN_RUNTIME_NO_MALLOC"
#endif

namespace curbside {
namespace {

// Both guards on for its lifetime; allocations() ends the count.
struct Guard {
  Guard() {
    Eigen::internal::set_is_malloc_allowed(false);
    testing::begin_counting_allocations();
  }
  long allocations() {
    counted_ = testing::end_counting_allocations();
    return counted_;
  }
  ~Guard() {
    if (counted_ < 0) (void)testing::end_counting_allocations();
    Eigen::internal::set_is_malloc_allowed(true);
  }

 private:
  long counted_ = -1;
};

TEST(NoMalloc, TheCounterSeesAllocations) {
  long seen = 0;
  {
    Guard g;
    void* volatile p = std::malloc(16);
    std::free(p);
    int* volatile q = new int(3);
    delete q;
    seen = g.allocations();
  }
  EXPECT_EQ(seen, 2);
}

TEST(NoMalloc, TheEigenGuardIsLive) {
  // With the guard set, an allocating Eigen expression must abort (assertions are on here).
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXf v(1000);
        v.setZero();
      },
      "heap allocation is forbidden");
}

void run_all_batch_sizes(const RandomBundleOptions& o, int max_batch, int step) {
  const Bundle b = make_random_bundle(o);
  auto model = Model::from_bundle(b);
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  auto ws = Workspace::create(**model, max_batch);
  ASSERT_TRUE(ws.ok());
  auto rows = testing::random_rows(b.config.dims, max_batch, 42);
  rows.pos[1][0] = 1e25f;  // refused out of range
  auto samples = rows.samples();
  samples[0].situational = nullptr;  // one rejected row exercises the error path too
  std::vector<PedestrianOutput> out(static_cast<size_t>(max_batch));
  InferOptions with_mu;
  with_mu.want_mu = true;
  for (int n = 1; n <= max_batch; n += (n < 64 ? 1 : step)) {
    long allocations = -1;
    ErrorCode e1, e2;
    {
      Guard g;
      e1 = (*model)->infer(samples.data(), n, *ws, out.data());
      e2 = (*model)->infer(samples.data(), n, *ws, out.data(), with_mu);
      allocations = g.allocations();
    }
    ASSERT_EQ(e1, ErrorCode::ok);
    ASSERT_EQ(e2, ErrorCode::ok);
    ASSERT_EQ(allocations, 0) << "batch " << n;
    ASSERT_EQ(out[0].status, ErrorCode::invalid_argument);
    if (n > 1) {
      ASSERT_EQ(out[1].error.problem, InputProblem::out_of_range);
    }
    if (n > 2) {
      ASSERT_TRUE(std::isfinite(out[n - 1].logit));
    }
  }
}

TEST(NoMalloc, TheNonFiniteOutputGuardNeverAllocates) {
  PedestrianOutput o;
  o.kl = std::numeric_limits<float>::infinity();
  long allocations = -1;
  bool rejected = false;
  {
    Guard g;
    rejected = reject_non_finite_output(o);
    allocations = g.allocations();
  }
  EXPECT_TRUE(rejected);
  EXPECT_EQ(o.status, ErrorCode::internal);
  EXPECT_EQ(allocations, 0);
}

TEST(NoMalloc, PercentilesAndBothAbstainReasonsNeverAllocate) {
  // The abstain threshold at the rows' median d2_cc and the ambiguity margin at their median
  // distance from the decision threshold put rows on every branch of the decision: decided, ambiguous, out of
  // distribution.
  Bundle b = make_random_bundle(RandomBundleOptions{});
  const auto rows = testing::random_rows(b.config.dims, 64, 9);
  const auto samples = rows.samples();
  std::vector<PedestrianOutput> out(64);
  {
    auto first = Model::from_bundle(b);
    ASSERT_TRUE(first.ok()) << first.status().to_string();
    auto ws = Workspace::create(**first, 64);
    ASSERT_EQ((*first)->infer(samples.data(), 64, *ws, out.data()), ErrorCode::ok);
    std::vector<float> d2cc, margin;
    for (const auto& o : out) {
      d2cc.push_back(o.d2_cc);
      margin.push_back(std::fabs(o.p_cal - b.config.calibration.threshold));
    }
    std::sort(d2cc.begin(), d2cc.end());
    std::sort(margin.begin(), margin.end());
    b.config.calibration.abstain_threshold = d2cc[32];
    b.config.uncertainty.ambiguity_margin = margin[32];
  }
  auto model = Model::from_bundle(b);
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  auto ws = Workspace::create(**model, 64);
  ASSERT_TRUE(ws.ok());
  long allocations = -1;
  {
    Guard g;
    ASSERT_EQ((*model)->infer(samples.data(), 64, *ws, out.data()), ErrorCode::ok);
    allocations = g.allocations();
  }
  EXPECT_EQ(allocations, 0);
  int seen[3] = {0, 0, 0};
  for (const auto& o : out) {
    ASSERT_EQ(o.status, ErrorCode::ok);
    ++seen[static_cast<int>(o.reason)];
    ASSERT_GE(o.d2_cc_percentile, 0.0f);
    ASSERT_LE(o.d2_cc_percentile, 1.0f);
  }
  EXPECT_GT(seen[static_cast<int>(AbstainReason::none)], 0);
  EXPECT_GT(seen[static_cast<int>(AbstainReason::ambiguous)], 0);
  EXPECT_GT(seen[static_cast<int>(AbstainReason::out_of_distribution)], 0);
}

TEST(NoMalloc, TinyModelInferNeverAllocatesForBatch1To64) { run_all_batch_sizes(RandomBundleOptions{}, 64, 1); }

TEST(NoMalloc, DefaultDimsInferNeverAllocatesForBatch1To256) {
  RandomBundleOptions o;
  o.d = 128;
  o.heads = 4;
  o.layers = 2;
  o.ff = 512;
  o.d_z = 32;
  o.n_att = 12;
  o.n_pos = 10;
  o.n_sit = 48;
  o.n_int = 12;
  run_all_batch_sizes(o, 256, 32);  // every size up to 64, then 96, 128, ..., 256
}

}  // namespace
}  // namespace curbside
