#include "curbside/train/toy_dataset.hpp"

#include <cmath>
#include <random>
#include <string>

namespace curbside::train {

data::FeatureDataset make_toy_dataset(const ToyDatasetOptions& opt) {
  const int dims[3] = {6, 10, 24};
  std::vector<FeatureSpec> features;
  for (int st = 0; st < 3; ++st) {
    for (int i = 0; i < dims[st]; ++i) {
      features.push_back({std::string(short_name(static_cast<Stream>(st))) + "_f" + std::to_string(i),
                          static_cast<Stream>(st), "1", "toy feature"});
    }
  }
  std::vector<FeaturePair> pairs = {
      {Stream::attention, 1, Stream::positional, 0},   {Stream::attention, 0, Stream::situational, 0},
      {Stream::attention, 2, Stream::positional, 2},   {Stream::positional, 1, Stream::situational, 2},
      {Stream::positional, 3, Stream::situational, 4}, {Stream::attention, 3, Stream::situational, 5}};
  data::FeatureDataset ds;
  ds.schema = FeatureSchema::create("toy-1", std::move(features), std::move(pairs)).value();
  std::mt19937_64 rng(opt.seed);
  std::normal_distribution<float> g(0.0f, 1.0f);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const char* names[3] = {"train", "val", "test"};
  const int64_t ns[3] = {opt.n_train, opt.n_val, opt.n_test};
  for (int k = 0; k < 3; ++k) {
    data::FeatureSplit s;
    s.name = names[k];
    s.n = ns[k];
    const int64_t first_shifted =
        k == 2 ? ns[k] - static_cast<int64_t>(std::llround(opt.shifted_fraction * static_cast<double>(ns[k]))) : ns[k];
    for (int64_t i = 0; i < s.n; ++i) {
      const bool shifted = i >= first_shifted;
      const float off = shifted ? 4.0f : 0.0f;
      std::vector<float>* dst[3] = {&s.attention, &s.positional, &s.situational};
      for (int st = 0; st < 3; ++st) {
        for (int f = 0; f < dims[st]; ++f) dst[st]->push_back(g(rng) + off);
      }
      const float* a = s.attention.data() + i * dims[0];
      const float* p = s.positional.data() + i * dims[1];
      const float* sit = s.situational.data() + i * dims[2];
      const double z = 1.5 * a[0] + 1.0 * p[1] - 1.2 * sit[2] + 0.8 * sit[3] + 1.0 * a[1] * p[0];
      const double post = 1.0 / (1.0 + std::exp(-z));
      const float y = u(rng) < post ? 1.0f : 0.0f;
      s.label.push_back(y);
      s.soft_label.push_back(y);
      s.disagreement.push_back(0.0f);
      s.bayes_posterior.push_back(static_cast<float>(post));
      s.shifted.push_back(shifted ? 1 : 0);
      s.keys.push_back(
          {"video_" + std::to_string(1000 + i / 50), "track_" + std::to_string(i % 50), static_cast<int>(i)});
    }
    ds.splits.push_back(std::move(s));
  }
  return ds;
}

}  // namespace curbside::train
