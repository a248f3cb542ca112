// Test helper: a small feature dataset with a known signal, two roles and a shifted family,
// for the holdout, grouping and CLI tests.
//   data::FeatureDataset ds = toy_features(1, 4000);
// Thread safety: pure function.
#pragma once

#include <cmath>
#include <random>
#include <string>

#include "curbside/data/feature_dataset.hpp"

namespace curbside::baselines {

// n windows per split (train, val, test), 40 per video, 10 per segment; the label follows
// sigmoid(2·a0 − p1 + a1·p0); every 4th video is a bystander's, every 5th shifted.
inline data::FeatureDataset toy_features(uint64_t seed, int64_t n) {
  std::vector<FeatureSpec> features;
  const int dims[3] = {2, 2, 2};
  for (int st = 0; st < 3; ++st)
    for (int i = 0; i < dims[st]; ++i)
      features.push_back({std::string(short_name(static_cast<Stream>(st))) + "_f" + std::to_string(i),
                          static_cast<Stream>(st), "1", "toy feature"});
  data::FeatureDataset ds;
  ds.schema =
      FeatureSchema::create("toy-baselines-1", std::move(features), {{Stream::attention, 1, Stream::positional, 0}})
          .value();
  ds.extractor_state = {{"toy", seed}};
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const char* name : {"train", "val", "test"}) {
    data::FeatureSplit s;
    s.name = name;
    s.n = n;
    for (int64_t i = 0; i < n; ++i) {
      for (auto* v : {&s.attention, &s.positional, &s.situational})
        for (int j = 0; j < 2; ++j) v->push_back(g(rng));
      const float* a = &s.attention[static_cast<size_t>(2 * i)];
      const float* p = &s.positional[static_cast<size_t>(2 * i)];
      const double post = 1.0 / (1.0 + std::exp(-(2.0 * a[0] - p[1] + a[1] * p[0])));
      const float y = u(rng) < post ? 1.0f : 0.0f;
      const int64_t video = i / 40;
      s.label.push_back(y);
      s.soft_label.push_back(y);
      s.disagreement.push_back(0.0f);
      s.bayes_posterior.push_back(static_cast<float>(post));
      s.shifted.push_back(video % 5 == 4 ? 1 : 0);
      s.bystander.push_back(video % 4 == 3 ? 1 : 0);
      s.keys.push_back({std::string(name) + "_video_" + std::to_string(video), "track_" + std::to_string(i / 10 % 4),
                        static_cast<int>(i)});
    }
    ds.splits.push_back(std::move(s));
  }
  return ds;
}

}  // namespace curbside::baselines
