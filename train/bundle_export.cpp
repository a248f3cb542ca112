#include "curbside/train/bundle_export.hpp"

#include <cmath>
#include <random>
#include <set>

#include "curbside/model/tensor_names.hpp"

namespace curbside::train {
namespace {

Tensor from_vector(const std::vector<float>& v) {
  Tensor t;
  t.shape = {static_cast<int64_t>(v.size())};
  t.data = v;
  return t;
}

Tensor from_matrix(const Eigen::MatrixXd& m) {
  Tensor t;
  t.shape = {m.rows(), m.cols()};
  t.data.resize(static_cast<size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c)
      t.data[static_cast<size_t>(r * m.cols() + c)] = static_cast<float>(m(r, c));
  }
  return t;
}

// Raw windows of the validation split, or the scaler probe (bundle_export.hpp), as engine
// inputs; `storage` holds the probe's values.
std::vector<RawSample> reference_windows(const Bundle& b, const ExportStats& stats, std::vector<float>& storage,
                                         std::string& split) {
  const int na = b.config.dims.in[0], np = b.config.dims.in[1], ns = b.config.dims.in[2];
  std::vector<RawSample> samples;
  if (stats.validation != nullptr) {
    const data::FeatureSplit& v = *stats.validation;
    split = v.name.empty() ? "val" : v.name;
    for (int64_t i = 0; i < v.n; ++i) {
      samples.push_back(
          {v.attention.data() + i * na, na, v.positional.data() + i * np, np, v.situational.data() + i * ns, ns});
    }
    return samples;
  }
  split = "scaler_probe";
  const int row = na + np + ns;
  storage.resize(static_cast<size_t>(kScalerProbeWindows) * static_cast<size_t>(row));
  std::mt19937 gen(2026);
  std::normal_distribution<float> z(0.0f, 1.0f);
  for (int r = 0; r < kScalerProbeWindows; ++r) {
    float* x = storage.data() + static_cast<size_t>(r) * static_cast<size_t>(row);
    int k = 0;
    for (int s = 0; s < kNumRawStreams; ++s) {
      const std::string sn = short_name(static_cast<Stream>(s));
      const auto& med = b.tensors.at("scaler." + sn + ".median").data;
      const auto& iqr = b.tensors.at("scaler." + sn + ".iqr").data;
      for (size_t i = 0; i < med.size(); ++i) x[k++] = med[i] + (iqr[i] == 0.0f ? 1.0f : iqr[i]) * z(gen);
    }
    samples.push_back({x, na, x + na, np, x + na + np, ns});
  }
  return samples;
}

}  // namespace

ModelDims to_dims(const IntentConfig& c) {
  ModelDims d;
  d.d = c.d;
  d.heads = c.heads;
  d.layers = c.layers;
  d.ff = c.ff;
  d.d_z = c.d_z;
  d.in = c.in_dim;
  return d;
}

Result<Bundle> make_bundle(IntentModule& module, const FeatureSchema& schema, const ExportStats& stats) {
  Bundle b;
  b.config.dims = to_dims(module->config());
  b.config.calibration = stats.calibration;
  b.schema = schema;
  const auto params = module->named_parameters();
  std::set<std::string> used;
  for (const TensorSpec& spec : expected_tensors(b.config.dims)) {
    Tensor t;
    const std::string& n = spec.name;
    if (n == "maha.mean") {
      t = from_matrix(stats.maha.mean);
      t.shape = {stats.maha.mean.size()};
    } else if (n == "maha.precision") {
      t = from_matrix(stats.maha.precision);
    } else if (n == "maha.class_means") {
      t = from_matrix(stats.maha.class_means);
    } else if (n == "maha.class_precision") {
      t = from_matrix(stats.maha.class_precision);
    } else if (n.rfind("scaler.", 0) == 0) {
      int s = -1;
      for (int j = 0; j < kNumStreams; ++j) {
        if (n.compare(7, 4, std::string(short_name(static_cast<Stream>(j))) + ".") == 0) s = j;
      }
      if (s < 0) return internal_error("export: unknown scaler tensor " + n);
      const bool median = n.size() > 6 && n.compare(n.size() - 6, 6, "median") == 0;
      t = from_vector(median ? stats.scalers[s].median : stats.scalers[s].iqr);
    } else {
      const torch::Tensor* p = params.find(n);
      if (p == nullptr) return internal_error("export: module has no parameter " + n);
      const torch::Tensor c = p->detach().to(torch::kFloat32).contiguous();
      t.shape = c.sizes().vec();
      t.data.assign(c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
      used.insert(n);
    }
    if (t.shape != spec.shape) {
      return internal_error("export: " + n + " has shape " + shape_to_string(t.shape) + ", expected " +
                            shape_to_string(spec.shape));
    }
    b.tensors.emplace(n, std::move(t));
  }
  for (const auto& kv : params) {
    if (used.count(kv.key()) == 0) return internal_error("export: parameter " + kv.key() + " is not in the §8 table");
  }
  std::vector<float> probe;
  UncertaintyFitOptions fo = stats.uncertainty;
  const std::vector<RawSample> windows = reference_windows(b, stats, probe, fo.split);
  auto fit = fit_uncertainty(b, windows.data(), static_cast<int64_t>(windows.size()), fo);
  if (!fit) return Status(fit.status().code(), "export: " + fit.status().message());
  b.config.uncertainty = fit->reference;
  CURBSIDE_RETURN_IF_ERROR(check_bundle(b));
  return b;
}

}  // namespace curbside::train
