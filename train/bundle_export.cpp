#include "curbside/train/bundle_export.hpp"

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
  CURBSIDE_RETURN_IF_ERROR(check_bundle(b));
  return b;
}

}  // namespace curbside::train
