#include "curbside/train/training_data.hpp"

#include <cmath>
#include <map>
#include <utility>

#include "curbside/eval/selective.hpp"

namespace curbside::train {
namespace {

const std::vector<float>& raw_stream(const data::FeatureSplit& s, Stream st) {
  switch (st) {
    case Stream::attention:
      return s.attention;
    case Stream::positional:
      return s.positional;
    default:
      return s.situational;
  }
}

const data::FeatureSplit* find_split(const data::FeatureDataset& ds, const std::string& name) {
  for (const auto& s : ds.splits) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

Result<ScaledSplit> scale_split(const data::FeatureSplit& in, const FeatureSchema& schema) {
  ScaledSplit out;
  out.name = in.name;
  out.n = in.n;
  for (int j = 0; j < kNumStreams; ++j) out.dim[j] = schema.dim(static_cast<Stream>(j));
  for (int j = 0; j < kNumRawStreams; ++j) {
    const auto st = static_cast<Stream>(j);
    const auto& raw = raw_stream(in, st);
    if (raw.size() != static_cast<size_t>(in.n) * static_cast<size_t>(out.dim[j])) {
      return invalid_argument("split " + in.name + ": stream " + to_string(st) + " has " + std::to_string(raw.size()) +
                              " values, expected n × dim = " + std::to_string(in.n) + " × " +
                              std::to_string(out.dim[j]));
    }
    for (size_t k = 0; k < raw.size(); ++k) {
      if (!std::isfinite(raw[k])) {
        const size_t i = k / static_cast<size_t>(out.dim[j]), f = k % static_cast<size_t>(out.dim[j]);
        return invalid_argument("split " + in.name + ": " + to_string(st) + "[" + std::to_string(f) + "] (" +
                                schema.feature(st, static_cast<int>(f)).name + ") of sample " + std::to_string(i) +
                                " is not finite");
      }
    }
    out.x[j] = raw;
  }
  out.x[3] = compute_interactions(in, schema);
  if (in.label.size() != static_cast<size_t>(in.n)) {
    return invalid_argument("split " + in.name + ": label has " + std::to_string(in.label.size()) +
                            " values, expected " + std::to_string(in.n));
  }
  out.label.resize(in.label.size());
  for (size_t i = 0; i < in.label.size(); ++i) {
    if (in.label[i] != 0.0f && in.label[i] != 1.0f) {
      return invalid_argument("split " + in.name + ": label[" + std::to_string(i) +
                              "] = " + std::to_string(in.label[i]) + ", expected 0 or 1");
    }
    out.label[i] = in.label[i] != 0.0f ? 1 : 0;
  }
  if (!in.soft_label.empty() && in.soft_label.size() != static_cast<size_t>(in.n)) {
    return invalid_argument("split " + in.name + ": soft_label has " + std::to_string(in.soft_label.size()) +
                            " values, expected " + std::to_string(in.n));
  }
  for (size_t i = 0; i < in.soft_label.size(); ++i) {
    const float v = in.soft_label[i];
    if (!(v >= 0.0f && v <= 1.0f)) {  // also refuses NaN
      return invalid_argument("split " + in.name + ": soft_label[" + std::to_string(i) + "] = " + std::to_string(v) +
                              ", expected a value in [0, 1]");
    }
  }
  out.soft_label = in.soft_label;
  out.bayes_posterior = in.bayes_posterior;
  out.shifted = in.shifted;
  out.bystander = in.bystander;
  out.keys = in.keys;
  return out;
}

std::vector<int> ids_by_key(const ScaledSplit& split, bool with_track) {
  std::map<std::pair<std::string, std::string>, int> ids;
  std::vector<int> out;
  out.reserve(split.keys.size());
  for (const auto& k : split.keys) {
    const auto key = std::make_pair(k.video, with_track ? k.track : std::string());
    out.push_back(ids.emplace(key, static_cast<int>(ids.size())).first->second);
  }
  return out;
}

}  // namespace

RobustScaler RobustScaler::fit(const std::vector<float>& rows, int64_t n, int cols) {
  RobustScaler s;
  s.median.assign(static_cast<size_t>(cols), 0.0f);
  s.iqr.assign(static_cast<size_t>(cols), 1.0f);
  if (n == 0) return s;
  std::vector<double> col(static_cast<size_t>(n));
  for (int c = 0; c < cols; ++c) {
    for (int64_t i = 0; i < n; ++i) col[static_cast<size_t>(i)] = rows[static_cast<size_t>(i * cols + c)];
    const double q25 = eval::quantile(col, 0.25), q50 = eval::quantile(col, 0.5);
    const double q75 = eval::quantile(col, 0.75);
    s.median[static_cast<size_t>(c)] = static_cast<float>(q50);
    const float iqr = static_cast<float>(q75 - q25);
    s.iqr[static_cast<size_t>(c)] = iqr == 0.0f ? 1.0f : iqr;
  }
  return s;
}

void RobustScaler::apply(std::vector<float>& rows) const {
  const size_t cols = median.size();
  if (cols == 0) return;
  for (size_t k = 0; k < rows.size(); ++k) {
    rows[k] = (rows[k] - median[k % cols]) / iqr[k % cols];
  }
}

std::vector<float> compute_interactions(const data::FeatureSplit& split, const FeatureSchema& schema) {
  const auto& pairs = schema.pairs();
  const size_t m = pairs.size();
  std::vector<float> out(static_cast<size_t>(split.n) * m);
  for (int64_t i = 0; i < split.n; ++i) {
    for (size_t k = 0; k < m; ++k) {
      const auto& pr = pairs[k];
      const float u = raw_stream(split, pr.u_stream)[static_cast<size_t>(i * schema.dim(pr.u_stream) + pr.u_index)];
      const float v = raw_stream(split, pr.v_stream)[static_cast<size_t>(i * schema.dim(pr.v_stream) + pr.v_index)];
      out[static_cast<size_t>(i) * m + k] = u * v;
    }
  }
  return out;
}

Result<TrainingData> prepare_training_data(const data::FeatureDataset& dataset, int ablate) {
  if (ablate < -1 || ablate >= kNumStreams) {
    return invalid_argument("ablate: stream index " + std::to_string(ablate) + " out of range");
  }
  TrainingData td;
  td.schema = dataset.schema;
  td.ablated_stream = ablate;
  for (int j = 0; j < kNumStreams; ++j) {
    if (td.schema.dim(static_cast<Stream>(j)) == 0) {
      return invalid_argument(std::string("feature schema: stream ") + to_string(static_cast<Stream>(j)) +
                              " has no features");
    }
  }
  const char* names[3] = {"train", "val", "test"};
  ScaledSplit* outs[3] = {&td.train, &td.val, &td.test};
  for (int k = 0; k < 3; ++k) {
    const data::FeatureSplit* s = find_split(dataset, names[k]);
    if (s == nullptr || (k < 2 && s->n == 0)) {
      if (k == 2 && s == nullptr) {  // no test split: allowed, reported as absent
        outs[k]->name = "test";
        for (int j = 0; j < kNumStreams; ++j) outs[k]->dim[j] = td.schema.dim(static_cast<Stream>(j));
        continue;
      }
      return not_found(std::string("feature dataset: split '") + names[k] + "' is missing or empty");
    }
    auto r = scale_split(*s, td.schema);
    if (!r) return r.status();
    *outs[k] = std::move(r.value());
  }
  for (int j = 0; j < kNumStreams; ++j) {
    td.scalers[j] = RobustScaler::fit(td.train.x[j], td.train.n, td.train.dim[j]);
  }
  // Columns whose information is removed by the ablation.
  std::array<std::vector<bool>, 4> zero;
  for (int j = 0; j < kNumStreams; ++j) zero[j].assign(static_cast<size_t>(td.train.dim[j]), ablate == j);
  if (ablate >= 0 && ablate < kNumRawStreams) {
    const auto& pairs = td.schema.pairs();
    for (size_t k = 0; k < pairs.size(); ++k) {
      if (static_cast<int>(pairs[k].u_stream) == ablate || static_cast<int>(pairs[k].v_stream) == ablate) {
        zero[3][k] = true;
      }
    }
  }
  for (ScaledSplit* s : outs) {
    for (int j = 0; j < kNumStreams; ++j) {
      td.scalers[j].apply(s->x[j]);
      const size_t cols = static_cast<size_t>(s->dim[j]);
      for (size_t k = 0; k < s->x[j].size(); ++k) {
        if (zero[j][k % cols]) s->x[j][k] = 0.0f;
      }
    }
  }
  return td;
}

std::vector<int> video_ids(const ScaledSplit& split) { return ids_by_key(split, false); }
std::vector<int> segment_ids(const ScaledSplit& split) { return ids_by_key(split, true); }

Result<int> parse_stream_name(const std::string& name) {
  if (name.empty() || name == "none") return -1;
  for (int j = 0; j < kNumStreams; ++j) {
    const auto s = static_cast<Stream>(j);
    if (name == to_string(s) || name == short_name(s)) return j;
  }
  return invalid_argument("--ablate: unknown stream '" + name + "' (expected att, pos, sit, int or none)");
}

}  // namespace curbside::train
