#include "curbside/baselines/design_matrix.hpp"

namespace curbside::baselines {

Eigen::MatrixXd design_matrix(const data::FeatureSplit& s, const FeatureSchema& schema, const StreamSelection& use) {
  const int da = schema.dim(Stream::attention), dp = schema.dim(Stream::positional);
  const int dsit = schema.dim(Stream::situational), di = schema.dim(Stream::interaction);
  const int cols = (use[0] ? da : 0) + (use[1] ? dp : 0) + (use[2] ? dsit : 0) + (use[3] ? di : 0);
  Eigen::MatrixXd x(s.n, cols);
  for (int64_t r = 0; r < s.n; ++r) {
    const float* a = &s.attention[static_cast<size_t>(r * da)];
    const float* p = &s.positional[static_cast<size_t>(r * dp)];
    const float* q = &s.situational[static_cast<size_t>(r * dsit)];
    int c = 0;
    if (use[0])
      for (int j = 0; j < da; ++j) x(r, c++) = a[j];
    if (use[1])
      for (int j = 0; j < dp; ++j) x(r, c++) = p[j];
    if (use[2])
      for (int j = 0; j < dsit; ++j) x(r, c++) = q[j];
    if (use[3]) {
      auto raw = [&](Stream st, int i) -> double {
        return st == Stream::attention ? a[i] : (st == Stream::positional ? p[i] : q[i]);
      };
      for (const auto& pr : schema.pairs()) x(r, c++) = raw(pr.u_stream, pr.u_index) * raw(pr.v_stream, pr.v_index);
    }
  }
  return x;
}

std::vector<int> binary_labels(const data::FeatureSplit& split) {
  std::vector<int> y(split.label.size());
  for (size_t i = 0; i < y.size(); ++i) y[i] = split.label[i] > 0.5f ? 1 : 0;
  return y;
}

}  // namespace curbside::baselines
