// ModelRegistry: the model currently served, swapped atomically on reload (RCU style). A reload
// loads and checks the bundle, runs it on built-in golden inputs (self_test), then publishes a
// new immutable ModelGeneration; threads pick it up between batches with refresh(), which costs
// one atomic load when nothing changed. Frames already in a batch finish on the generation they
// started with (the shared_ptr keeps it alive).
// With a perception-only companion (ModelGeneration::perception), both bundles load, self-test
// and swap together, and must share a feature schema and extractor state.
//   auto reg = ModelRegistry::create("model/default", "model/perception-only");   // or ("model/default")
//   std::shared_ptr<const ModelGeneration> g;  reg->refresh(g);   // per thread, per batch
//   Status s = reg->reload("models/curbside-v2");            // any thread; old model kept on error
// Thread safety: refresh() from any number of threads (lock-free unless a swap happened);
// reload() serialised internally.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "curbside/base/status.hpp"
#include "curbside/data/feature_extractor.hpp"
#include "curbside/model/model.hpp"

namespace curbside::service {

struct ModelGeneration {
  uint64_t generation = 0;  // 1, 2, ... in load order
  std::shared_ptr<const Model> model;
  std::string dir;   // where it was loaded from
  std::string name;  // provenance.name, else the directory's base name (<= 63 chars)
  std::string weights_sha256;
  uint64_t schema_hash = 0;
  int dims[3] = {0, 0, 0};  // raw stream sizes att, pos, sit
  // The bundle's fitted feature extractor (its extractor_state), which featurises observations;
  // null when the bundle has none or it does not match the model's schema (observations are
  // then answered UNAVAILABLE, naming why: extractor_note).
  std::shared_ptr<const data::FeatureExtractor> extractor;
  std::string extractor_note;
  // The bundle that answers observation frames carrying no annotator input (no description and
  // no driving decision in any window: perception_routing.hpp); null without --perception-model.
  // Same generation number, schema and extractor state as this one.
  std::shared_ptr<const ModelGeneration> perception;
  // Where the two flags that routing reads sit in their streams (set with `perception`).
  int no_description_index = -1;    // attention stream
  int decision_missing_index = -1;  // situational stream
};

// Loads a bundle into a generation (not yet published) and runs self_test on it.
[[nodiscard]] Result<std::shared_ptr<const ModelGeneration>> load_generation(const std::string& dir,
                                                                             uint64_t generation);
// The same for a bundle and its perception-only companion (perception_dir; "" = none): the
// companion must have an extractor, the same schema hash and the same extractor state, and the
// schema the two routing flags. Errors name perception_model.
[[nodiscard]] Result<std::shared_ptr<const ModelGeneration>> load_generation(const std::string& dir,
                                                                             const std::string& perception_dir,
                                                                             uint64_t generation);

// Runs the model on built-in inputs (zeros, and a deterministic pattern spanning +-4 in every
// feature, batch sizes 1 and 32): every row must come back ok with p in [0, 1], finite scores
// and attention rows summing to 1 (1e-3). The message names what failed.
[[nodiscard]] Status self_test(const Model& model);

class ModelRegistry {
 public:
  [[nodiscard]] static Result<std::unique_ptr<ModelRegistry>> create(const std::string& dir,
                                                                     const std::string& perception_dir = "");

  // Replaces `local` with the current generation if it is not already the current one.
  // Returns true if it changed.
  bool refresh(std::shared_ptr<const ModelGeneration>& local) const;
  std::shared_ptr<const ModelGeneration> current() const;
  uint64_t generation() const noexcept { return generation_.load(std::memory_order_acquire); }

  // Loads `dir` (empty: the directory of the current generation) and the companion from the
  // directory given to create(), self-tests both, swaps.
  [[nodiscard]] Status reload(const std::string& dir);

 private:
  ModelRegistry() = default;
  mutable std::mutex mutex_;  // guards current_; taken only when generation_ changed
  std::shared_ptr<const ModelGeneration> current_;
  std::string perception_dir_;  // fixed at create()
  std::atomic<uint64_t> generation_{0};
  std::mutex reload_mutex_;
};

}  // namespace curbside::service
