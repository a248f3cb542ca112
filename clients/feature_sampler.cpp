#include "curbside/clients/feature_sampler.hpp"

#include <string>

namespace curbside::client {

Result<FeatureSampler> FeatureSampler::from_bundle(const Bundle& bundle, uint32_t seed) {
  FeatureSampler s;
  s.rng_.seed(seed);
  for (int k = 0; k < kNumRawStreams; ++k) {
    const std::string p = std::string("scaler.") + short_name(static_cast<Stream>(k)) + ".";
    auto m = bundle.tensors.find(p + "median");
    auto q = bundle.tensors.find(p + "iqr");
    if (m == bundle.tensors.end() || q == bundle.tensors.end()) {
      return invalid_argument("model.safetensors: " + p + "median/iqr: missing");
    }
    const size_t n = static_cast<size_t>(bundle.schema.dim(static_cast<Stream>(k)));
    if (m->second.data.size() != n || q->second.data.size() != n) {
      return invalid_argument("model.safetensors: " + p + "median: " + std::to_string(m->second.data.size()) +
                              " values, the schema has " + std::to_string(n));
    }
    s.median_[static_cast<size_t>(k)] = m->second.data;
    s.sigma_[static_cast<size_t>(k)].resize(n);
    for (size_t i = 0; i < n; ++i) s.sigma_[static_cast<size_t>(k)][i] = q->second.data[i] / 1.349f;
  }
  return s;
}

void FeatureSampler::fill(msg::PedestrianFeatures& p) {
  std::vector<float>* out[3] = {&p.attention(), &p.positional(), &p.situational()};
  for (size_t k = 0; k < 3; ++k) {
    out[k]->resize(median_[k].size());
    for (size_t i = 0; i < median_[k].size(); ++i) (*out[k])[i] = median_[k][i] + sigma_[k][i] * normal_(rng_);
  }
}

}  // namespace curbside::client
