// Reads the sidecar ROOT/synthetic_truth.json that curbside-synth writes (format
// curbside-synthetic-truth-1, docs/data.md): per sample key the exact Bayes posterior
// P(label = 1 | window), the latent-intent posterior and the `shifted` flag of its video.
//   auto truth = load_synthetic_truth(root + "/synthetic_truth.json");
//   if (const SyntheticSample* s = truth->find("video_0001", "track_3-0", 153)) use(s->p_label);
// Thread safety: immutable after loading; share const.
#pragma once

#include <map>
#include <string>
#include <tuple>

#include "model/status.hpp"

namespace curbside::data {

struct SyntheticSample {
  float p_label = 0;   // P(PSI label = 1 | the 15 observed frames)
  float p_latent = 0;  // P(latent intent = 1 at the label frame | the 15 observed frames)
  int label = 0;       // the generator's PSI label (the reader computes the same)
  bool shifted = false;
};

class SyntheticTruth {
 public:
  const SyntheticSample* find(const std::string& video, const std::string& track, int frame) const;
  size_t size() const noexcept { return samples_.size(); }

 private:
  friend Result<SyntheticTruth> load_synthetic_truth(const std::string& path);
  std::map<std::tuple<std::string, std::string, int>, SyntheticSample> samples_;
};

[[nodiscard]] Result<SyntheticTruth> load_synthetic_truth(const std::string& path);

}  // namespace curbside::data
