// The serving engine's model: immutable weights packed for the kernels, loaded from a checked
// bundle, shared const by every worker thread. infer() runs MODEL.md §1-§6 for a batch of
// pedestrians using only the caller's Workspace: no heap allocation, no exceptions, no locks.
//   auto model = Model::load("model/default");          // Result<std::shared_ptr<const Model>>
//   auto ws = Workspace::create(**model, 64);                 // per thread, at start-up
//   std::vector<PedestrianOutput> out(n);                     // preallocated by the caller
//   ErrorCode e = (*model)->infer(samples, n, *ws, out.data());
// Thread safety: a Model is immutable; infer() may run concurrently on different Workspaces.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "curbside/model/aligned_buffer.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/model/classification_head.hpp"
#include "curbside/model/highway_encoder.hpp"
#include "curbside/model/inference_types.hpp"
#include "curbside/model/model_config.hpp"
#include "curbside/model/multihead_attention.hpp"
#include "curbside/model/packed_linear.hpp"
#include "curbside/model/transformer_layer.hpp"
#include "curbside/model/uncertainty_head.hpp"
#include "curbside/model/workspace.hpp"

namespace curbside {

class Model {
 public:
  // check_bundle() first, then packs every weight into one arena.
  static Result<std::shared_ptr<const Model>> from_bundle(const Bundle& bundle);
  static Result<std::shared_ptr<const Model>> load(const std::string& bundle_dir);

  const ModelConfig& config() const noexcept { return config_; }
  const ModelDims& dims() const noexcept { return config_.dims; }
  const FeatureSchema& schema() const noexcept { return schema_; }
  std::size_t weight_bytes() const noexcept { return arena_.bytes(); }
  // Stream s's RobustScaler (MODEL.md §1), dims().in[s] floats each: the medians and the IQRs
  // the engine divides by (0 replaced by 1). A raw value v is accepted while
  // |v - median| / iqr <= kMaxScaledInput, so median ± kMaxScaledInput * iqr spans the range.
  const float* scaler_median(Stream s) const noexcept { return median_[static_cast<int>(s)]; }
  const float* scaler_iqr(Stream s) const noexcept { return iqr_[static_cast<int>(s)]; }

  // Answers out[0..n) for samples[0..n). A sample whose stream sizes are wrong, whose raw
  // values (or interaction products) are not finite, or with a raw value more than
  // kMaxScaledInput IQRs from its median gets status invalid_argument and an InputError; a
  // sample whose outputs come out non-finite gets status internal (non_finite_output); both are
  // filled as rejected rows (NaN, abstain). The others are answered normally, every output
  // finite. Returns invalid_argument (and writes nothing) if n < 0, n > ws.max_batch() or ws
  // was created for different dims; ok otherwise.
  [[nodiscard]] ErrorCode infer(const RawSample* samples, int n, Workspace& ws, PedestrianOutput* out,
                                const InferOptions& options = InferOptions()) const noexcept;

 private:
  Model() = default;
  void forward_chunk(const RawSample* samples, int rows, Workspace& ws, PedestrianOutput* out,
                     float* mu_out) const noexcept;
  bool prepare_row(const RawSample& s, Workspace& ws, int r, InputError* error) const noexcept;

  ModelConfig config_;
  FeatureSchema schema_;
  std::vector<FeaturePair> pairs_;  // interaction pair list (MODEL.md §1), from the schema
  AlignedBuffer arena_;             // every weight below points into it

  const float* median_[4] = {};           // scaler.<s>.median
  const float* iqr_[4] = {};              // scaler.<s>.iqr with 0 replaced by 1 (MODEL.md §1)
  HighwayEncoder enc_[4];                 // enc.att, enc.pos, enc.sit, enc.int (+ stream_emb rows)
  std::vector<TransformerLayer> layers_;  // layers.<l>
  MultiheadAttention xattn_;              // xattn.*
  PackedLinear z_proj_;                   // [head.l0; vae.mu; vae.lv]: all three read z
  ClassificationHead head_;               // head.*
  UncertaintyHead uncertainty_;           // maha.*
};

}  // namespace curbside
