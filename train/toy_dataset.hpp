// A small in-memory feature dataset with a known logistic signal, for tests and for measuring
// training throughput before real/synthetic feature files exist. Not the project's synthetic
// scene generator (that is data/ + curbside-synth); only a stand-in with an exact posterior.
//   ToyDatasetOptions o; o.n_train = 2000;
//   data::FeatureDataset ds = make_toy_dataset(o);   // bayes_posterior filled
// Thread safety: pure function.
#pragma once

#include <cstdint>

#include "curbside/data/feature_dataset.hpp"

namespace curbside::train {

struct ToyDatasetOptions {
  int64_t n_train = 2000, n_val = 500, n_test = 500;
  uint64_t seed = 1;
  double shifted_fraction = 0.1;  // last fraction of test samples drawn shifted (OOD)
};

// Streams: attention 6, positional 10, situational 24 features, 6 cross-stream pairs. Features
// are N(0,1) (shifted test samples: N(4,1) on every feature); the label is Bernoulli of
// sigmoid(1.5 a0 + 1.0 p1 - 1.2 s2 + 0.8 s3 + 1.0 a1 p0), which is bayes_posterior.
data::FeatureDataset make_toy_dataset(const ToyDatasetOptions& opt);

}  // namespace curbside::train
