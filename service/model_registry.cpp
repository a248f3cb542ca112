#include "curbside/service/model_registry.hpp"

#include <cmath>
#include <vector>

#include "curbside/model/bundle.hpp"
#include "curbside/model/workspace.hpp"

namespace curbside::service {
namespace {

std::string base_name(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  const auto slash = dir.find_last_of('/');
  return slash == std::string::npos ? dir : dir.substr(slash + 1);
}

}  // namespace

Status self_test(const Model& model) {
  const int dims[3] = {model.dims().input_dim(Stream::attention), model.dims().input_dim(Stream::positional),
                       model.dims().input_dim(Stream::situational)};
  constexpr int kRows = 32;
  std::vector<float> values[3];
  for (int s = 0; s < 3; ++s) {
    values[s].resize(static_cast<size_t>(kRows * dims[s]));
    for (int r = 0; r < kRows; ++r) {
      for (int i = 0; i < dims[s]; ++i) {
        // Row 0 is every median; the others sweep median ± 4 IQRs with a different phase per
        // feature: the range real windows span (the engine refuses values beyond K IQRs).
        const float wave =
            r == 0 ? 0.0f : 4.0f * std::sin(0.7f * static_cast<float>(r) + 1.3f * static_cast<float>(i + 7 * s));
        const auto stream = static_cast<Stream>(s);
        values[s][static_cast<size_t>(r * dims[s] + i)] =
            model.scaler_median(stream)[i] + wave * model.scaler_iqr(stream)[i];
      }
    }
  }
  std::vector<RawSample> samples(kRows);
  for (int r = 0; r < kRows; ++r) {
    samples[static_cast<size_t>(r)] =
        RawSample{values[0].data() + r * dims[0], dims[0], values[1].data() + r * dims[1], dims[1],
                  values[2].data() + r * dims[2], dims[2]};
  }
  auto ws = Workspace::create(model, kRows);
  if (!ws) return internal_error("self-test: " + ws.status().message());
  std::vector<PedestrianOutput> out(kRows);
  for (int n : {1, kRows}) {
    if (model.infer(samples.data(), n, *ws, out.data()) != ErrorCode::ok) {
      return internal_error("self-test: infer refused a batch of " + std::to_string(n));
    }
    for (int r = 0; r < n; ++r) {
      const PedestrianOutput& o = out[static_cast<size_t>(r)];
      const std::string row = "self-test row " + std::to_string(r) + " (batch " + std::to_string(n) + "): ";
      if (o.status != ErrorCode::ok) return internal_error(row + "rejected: " + describe(o.error));
      if (!(o.p_raw >= 0.0f && o.p_raw <= 1.0f) || !(o.p_cal >= 0.0f && o.p_cal <= 1.0f)) {
        return internal_error(row + "p_raw/p_cal outside [0, 1]");
      }
      if (!std::isfinite(o.kl_score) || !std::isfinite(o.d2) || !std::isfinite(o.d2_cc)) {
        return internal_error(row + "kl_score, d2 or d2_cc not finite");
      }
      for (float pct : {o.kl_percentile, o.d2_percentile, o.d2_cc_percentile}) {
        if (!(pct >= 0.0f && pct <= 1.0f)) return internal_error(row + "a percentile outside [0, 1]");
      }
      for (int t = 0; t < 4; ++t) {
        float sum = 0.0f;
        for (int u = 0; u < 4; ++u) sum += o.attention[t][u];
        if (!(std::fabs(sum - 1.0f) <= 1e-3f))
          return internal_error(row + "attention row " + std::to_string(t) + " sums to " + std::to_string(sum));
      }
    }
  }
  return Status::ok_status();
}

Result<std::shared_ptr<const ModelGeneration>> load_generation(const std::string& dir, uint64_t generation) {
  auto bundle = load_bundle(dir);
  if (!bundle) return bundle.status();
  auto model = Model::from_bundle(*bundle);
  if (!model) return model.status();
  CURBSIDE_RETURN_IF_ERROR(self_test(**model));
  auto g = std::make_shared<ModelGeneration>();
  g->generation = generation;
  g->model = *model;
  g->dir = dir;
  const auto& prov = bundle->provenance;
  g->name = prov.is_object() && prov.contains("name") && prov["name"].is_string() ? prov["name"].get<std::string>()
                                                                                  : base_name(dir);
  if (g->name.size() > 63) g->name.resize(63);
  g->weights_sha256 = bundle->weights_sha256.substr(0, 64);
  g->schema_hash = (*model)->schema().hash();
  g->dims[0] = (*model)->dims().input_dim(Stream::attention);
  g->dims[1] = (*model)->dims().input_dim(Stream::positional);
  g->dims[2] = (*model)->dims().input_dim(Stream::situational);
  auto fx = data::FeatureExtractor::from_state(bundle->extractor_state);
  if (!fx) {
    g->extractor_note = "the model has no feature extractor for observations (" + fx.status().message() + ")";
  } else if (fx->schema().hash() != g->schema_hash) {
    g->extractor_note = "the model's feature extractor does not match its schema";
  } else {
    g->extractor = std::make_shared<const data::FeatureExtractor>(std::move(*fx));
  }
  if (g->extractor_note.size() > 200) g->extractor_note.resize(200);
  for (int s = 0; s < 3; ++s) {
    if (g->dims[s] > 96) {
      return invalid_argument(dir + "/model.json: dims.inputs: stream " + std::to_string(s) + " has " +
                              std::to_string(g->dims[s]) + " features, more than MAX_STREAM_FEATURES = 96");
    }
  }
  return std::shared_ptr<const ModelGeneration>(std::move(g));
}

Result<std::shared_ptr<const ModelGeneration>> load_generation(const std::string& dir,
                                                               const std::string& perception_dir, uint64_t generation) {
  auto main = load_generation(dir, generation);
  if (!main || perception_dir.empty()) return main;
  auto companion = load_generation(perception_dir, generation);
  if (!companion) return invalid_argument("perception_model: " + companion.status().message());
  const ModelGeneration& m = **main;
  const ModelGeneration& c = **companion;
  const std::string which = "perception_model: " + perception_dir + " ";
  if (!m.extractor) return invalid_argument(which + "is given, but " + dir + " has no extractor: " + m.extractor_note);
  if (!c.extractor) return invalid_argument(which + "has no extractor: " + c.extractor_note);
  if (c.schema_hash != m.schema_hash) {
    return invalid_argument(which + "has schema hash " + std::to_string(c.schema_hash) + ", " + dir + " has " +
                            std::to_string(m.schema_hash));
  }
  // Both answer from the windows one extractor made, so its fitted state must be the same.
  if (c.extractor->state() != m.extractor->state()) {
    return invalid_argument(which + "has another extractor_state than " + dir);
  }
  const FeatureSchema& schema = m.model->schema();
  auto g = std::make_shared<ModelGeneration>(m);
  g->no_description_index = schema.index_of(Stream::attention, "no_description");
  g->decision_missing_index = schema.index_of(Stream::situational, "decision_missing");
  if (g->no_description_index < 0 || g->decision_missing_index < 0) {
    return invalid_argument(which +
                            "is given, but the schema has no no_description (attention) or "
                            "decision_missing (situational) feature to route by");
  }
  g->perception = *companion;
  return std::shared_ptr<const ModelGeneration>(std::move(g));
}

Result<std::unique_ptr<ModelRegistry>> ModelRegistry::create(const std::string& dir,
                                                             const std::string& perception_dir) {
  auto g = load_generation(dir, perception_dir, 1);
  if (!g) return g.status();
  std::unique_ptr<ModelRegistry> r(new ModelRegistry());
  r->perception_dir_ = perception_dir;
  r->current_ = *g;
  r->generation_.store(1, std::memory_order_release);
  return r;
}

bool ModelRegistry::refresh(std::shared_ptr<const ModelGeneration>& local) const {
  const uint64_t g = generation_.load(std::memory_order_acquire);
  if (local && local->generation == g) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  local = current_;
  return true;
}

std::shared_ptr<const ModelGeneration> ModelRegistry::current() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return current_;
}

Status ModelRegistry::reload(const std::string& dir) {
  std::lock_guard<std::mutex> serial(reload_mutex_);
  const std::string from = dir.empty() ? current()->dir : dir;
  auto g = load_generation(from, perception_dir_, generation_.load() + 1);
  if (!g) return g.status();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    current_ = *g;
    generation_.store((*g)->generation, std::memory_order_release);
  }
  return Status::ok_status();
}

}  // namespace curbside::service
